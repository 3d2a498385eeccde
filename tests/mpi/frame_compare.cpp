// frame_compare A B: whether two frames (.vtu or .pvtu, read with VTK) hold the same particles —
// points, every point array and every field-data value equal bit for bit, the particles matched by
// (kind, id) whatever their order in the files (a .pvtu's pieces come rank by rank). Exit 0: the
// same; 1: they differ (the first difference on stderr); 2: a file cannot be read.
// Arrays of strings (a DEM run's field data crs_wkt, crs_name, axes) compare as strings: they are
// vtkStringArrays, not vtkDataArrays (taking them for vtkDataArrays was issue 28's segfault).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include <vtkAbstractArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace {

vtkSmartPointer<vtkUnstructuredGrid> read(const std::string& file) {
  const bool parallel = file.size() > 5 && file.compare(file.size() - 5, 5, ".pvtu") == 0;
  vtkSmartPointer<vtkXMLReader> reader;
  if (parallel) reader = vtkSmartPointer<vtkXMLPUnstructuredGridReader>::New();
  else reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  if (!reader->CanReadFile(file.c_str())) return nullptr;
  reader->SetFileName(file.c_str());
  reader->Update();
  auto* grid = vtkUnstructuredGrid::SafeDownCast(reader->GetOutputDataObject(0));
  if (!grid || reader->GetErrorCode() != 0) return nullptr;
  return grid;
}

// Point indices ordered by (kind, id).
std::vector<vtkIdType> by_identity(vtkUnstructuredGrid* g) {
  vtkDataArray* kind = g->GetPointData()->GetArray("kind");
  vtkDataArray* id = g->GetPointData()->GetArray("id");
  std::vector<vtkIdType> order(g->GetNumberOfPoints());
  std::iota(order.begin(), order.end(), vtkIdType{0});
  if (!kind || !id) return order;
  std::sort(order.begin(), order.end(), [&](vtkIdType a, vtkIdType b) {
    const double ka = kind->GetComponent(a, 0), kb = kind->GetComponent(b, 0);
    return ka != kb ? ka < kb : id->GetComponent(a, 0) < id->GetComponent(b, 0);
  });
  return order;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

int differ(const std::string& what) {
  std::fprintf(stderr, "frame_compare: %s\n", what.c_str());
  return 1;
}

std::string name_of(vtkAbstractArray* x) { return x->GetName() ? x->GetName() : "(unnamed)"; }

// "": x's tuple ia equals y's tuple ib (numbers bit for bit, strings character for character);
// else what differs.
std::string tuple_differs(vtkAbstractArray* x, vtkAbstractArray* y, vtkIdType ia, vtkIdType ib) {
  auto* dx = vtkDataArray::SafeDownCast(x);
  auto* dy = vtkDataArray::SafeDownCast(y);
  auto* sx = vtkStringArray::SafeDownCast(x);
  auto* sy = vtkStringArray::SafeDownCast(y);
  const int nc = x->GetNumberOfComponents();
  for (int c = 0; c < nc; ++c) {
    const vtkIdType i = ia * nc + c, j = ib * nc + c;
    if (dx && dy ? !same_bits(dx->GetComponent(ia, c), dy->GetComponent(ib, c))
        : sx && sy ? sx->GetValue(i) != sy->GetValue(j)
                   : x->GetVariantValue(i) != y->GetVariantValue(j))
      return "differs";
  }
  return "";
}

// "": the arrays are of one kind, type and shape (of n tuples at least); else what is wrong.
std::string shape_differs(vtkAbstractArray* x, vtkAbstractArray* y, vtkIdType n) {
  if (!y) return "not in both";
  if (y->GetDataType() != x->GetDataType() || y->GetNumberOfComponents() != x->GetNumberOfComponents())
    return std::string("of another type (") + x->GetDataTypeAsString() + " x " + std::to_string(x->GetNumberOfComponents()) +
           " against " + y->GetDataTypeAsString() + " x " + std::to_string(y->GetNumberOfComponents()) + ")";
  if (x->GetNumberOfTuples() < n || y->GetNumberOfTuples() < n) return "too short";
  return "";
}

// The point arrays, particle by particle in (kind, id) order.
int compare_points(vtkPointData* da, vtkPointData* db, const std::vector<vtkIdType>& ia, const std::vector<vtkIdType>& ib) {
  if (da->GetNumberOfArrays() != db->GetNumberOfArrays() || da->GetNumberOfArrays() == 0)
    return differ(std::to_string(da->GetNumberOfArrays()) + " point arrays against " +
                  std::to_string(db->GetNumberOfArrays()));
  const vtkIdType n = static_cast<vtkIdType>(ia.size());
  for (int k = 0; k < da->GetNumberOfArrays(); ++k) {
    vtkAbstractArray* x = da->GetAbstractArray(k);
    vtkAbstractArray* y = db->GetAbstractArray(x->GetName());
    if (const std::string why = shape_differs(x, y, n); !why.empty())
      return differ("point array " + name_of(x) + ": " + why);
    for (vtkIdType i = 0; i < n; ++i)
      if (!tuple_differs(x, y, ia[i], ib[i]).empty())
        return differ("point array " + name_of(x) + " differs at particle " + std::to_string(i) + " (by kind and id)");
  }
  return 0;
}

// The field data: every array's first tuple (a .pvtu's merged pieces may repeat it).
int compare_field_data(vtkFieldData* fa, vtkFieldData* fb) {
  if (fa->GetNumberOfArrays() != fb->GetNumberOfArrays() || fa->GetNumberOfArrays() == 0)
    return differ(std::to_string(fa->GetNumberOfArrays()) + " field-data arrays against " +
                  std::to_string(fb->GetNumberOfArrays()));
  for (int k = 0; k < fa->GetNumberOfArrays(); ++k) {
    vtkAbstractArray* x = fa->GetAbstractArray(k);
    vtkAbstractArray* y = fb->GetAbstractArray(x->GetName());
    std::string why = shape_differs(x, y, 1);
    if (why.empty()) why = tuple_differs(x, y, 0, 0);
    if (!why.empty()) return differ("field data " + name_of(x) + ": " + why);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: frame_compare A.vtu|A.pvtu B.vtu|B.pvtu\n");
    return 2;
  }
  vtkSmartPointer<vtkUnstructuredGrid> a = read(argv[1]), b = read(argv[2]);
  for (int k = 0; k < 2; ++k)
    if (!(k == 0 ? a : b)) {
      std::fprintf(stderr, "frame_compare: cannot read %s\n", argv[1 + k]);
      return 2;
    }
  const vtkIdType n = a->GetNumberOfPoints();
  if (n != b->GetNumberOfPoints())
    return differ(std::to_string(n) + " points against " + std::to_string(b->GetNumberOfPoints()));
  const std::vector<vtkIdType> ia = by_identity(a), ib = by_identity(b);
  for (vtkIdType i = 0; i < n; ++i) {
    double pa[3], pb[3];
    a->GetPoint(ia[i], pa);
    b->GetPoint(ib[i], pb);
    for (int c = 0; c < 3; ++c)
      if (!same_bits(pa[c], pb[c])) return differ("point " + std::to_string(i) + " (by kind and id) differs");
  }
  if (const int rc = compare_points(a->GetPointData(), b->GetPointData(), ia, ib)) return rc;
  return compare_field_data(a->GetFieldData(), b->GetFieldData());
}
