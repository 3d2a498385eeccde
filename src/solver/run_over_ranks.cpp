#include "solver/run_over_ranks.hpp"

#include <cstring>

#include "parallel/reductions.hpp"

namespace gransph {

std::vector<CheckpointPiece> gather_pieces(const Communicator& comm, const CheckpointPiece& mine) {
  Communicator::Bytes b(mine.file.begin(), mine.file.end());
  b.push_back('\0');
  for (const std::uint64_t v : {mine.length, mine.checksum}) {
    const char* at = reinterpret_cast<const char*>(&v);
    b.insert(b.end(), at, at + sizeof v);
  }
  const Communicator::Bytes all = comm.gather(b);
  std::vector<CheckpointPiece> pieces;
  for (const char* r = all.data(); r < all.data() + all.size();) {
    CheckpointPiece p;
    p.file = r;
    r += p.file.size() + 1;
    std::memcpy(&p.length, r, sizeof p.length);
    std::memcpy(&p.checksum, r + sizeof p.length, sizeof p.checksum);
    r += 2 * sizeof(std::uint64_t);
    pieces.push_back(p);
  }
  return pieces;
}

template <int Dim>
BulkExtent bulk_over_ranks(const Communicator& comm, const FrameOutput<Dim>& output, const Particles<Dim>& owned) {
  return bulk_of_ranks(comm, output.bulk_runs(owned), [&](std::vector<BulkRun> all) { return output.bulk_of(std::move(all)); });
}

template <int Dim>
double write_frame_over_ranks(const Communicator& comm, const Solver<Dim>& solver, FrameOutput<Dim>& output,
                              TimeStepRecord& time_step, bool tally, double rho0) {
  const Particles<Dim> owned = solver.slabs()->owned(solver.particles());
  on_all_ranks(comm, [&] { output.write_piece(owned, solver.time(), comm.rank()); });
  const BulkExtent bulk = bulk_over_ranks(comm, output, owned);
  // On a DEM: the travel from the release's crown, and the hazard maps' sample (io/hazard_maps.hpp).
  const std::optional<HazardMaps::Travel> travel = output.sample_hazard_maps(owned, solver.time(), bulk, profile_reduce(comm));
  FramePartial part = output.partial(owned, bulk);
  enum class Max { speed2, bulk_speed2, height, minus_density_ratio_min, density_ratio_max, count };
  Named<Max> maxima;
  maxima[Max::speed2] = part.max_speed2, maxima[Max::bulk_speed2] = part.bulk_max_speed2;
  maxima[Max::height] = part.max_height;
  TimeStepRecord mine_rho;  // this rank's ρ/ρ₀ range
  tally_density(mine_rho, owned, rho0);
  maxima[Max::minus_density_ratio_min] = -mine_rho.density_ratio_min;
  maxima[Max::density_ratio_max] = mine_rho.density_ratio_max;
  comm.max(maxima);
  enum class Count { flowing, flowing_stress_free, count };
  Named<Count, long> counts;
  counts[Count::flowing] = part.flowing, counts[Count::flowing_stress_free] = part.flowing_stress_free;
  comm.sum(counts);
  const char* ke = reinterpret_cast<const char*>(&part.kinetic_energy);
  const Communicator::Bytes energies = comm.gather(Communicator::Bytes(ke, ke + sizeof part.kinetic_energy));
  double bulk_max_speed = 0.0;
  on_all_ranks(comm, [&] {
    if (comm.rank() != 0) return output.advance();
    FramePartial all{0,
                     maxima[Max::speed2],
                     maxima[Max::bulk_speed2],
                     maxima[Max::height],
                     counts[Count::flowing],
                     counts[Count::flowing_stress_free]};
    for (std::size_t r = 0; r < energies.size() / sizeof(FixedPointSum); ++r) {
      FixedPointSum e;
      std::memcpy(&e, energies.data() + r * sizeof e, sizeof e);
      all.kinetic_energy += e;
    }
    if (tally) {
      time_step.density_ratio_min = std::min(time_step.density_ratio_min, -maxima[Max::minus_density_ratio_min]);
      time_step.density_ratio_max = std::max(time_step.density_ratio_max, maxima[Max::density_ratio_max]);
    }
    FrameDiagnostics d = output.diagnostics(all, bulk, solver.time());
    if (travel) d.horizontal_travel = travel->horizontal, d.travel_angle = travel->angle;
    bulk_max_speed = output.write_measured(d, comm.size()).bulk_max_speed;
  });
  comm.broadcast(bulk_max_speed);
  return bulk_max_speed;
}

template BulkExtent bulk_over_ranks<2>(const Communicator&, const FrameOutput<2>&, const Particles<2>&);
template BulkExtent bulk_over_ranks<3>(const Communicator&, const FrameOutput<3>&, const Particles<3>&);
template double write_frame_over_ranks<2>(const Communicator&, const Solver<2>&, FrameOutput<2>&, TimeStepRecord&,
                                          bool, double);
template double write_frame_over_ranks<3>(const Communicator&, const Solver<3>&, FrameOutput<3>&, TimeStepRecord&,
                                          bool, double);

}  // namespace gransph
