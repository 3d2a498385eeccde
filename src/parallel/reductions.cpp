#include "parallel/reductions.hpp"

#include <cstring>

namespace gransph {

BulkExtent bulk_of_ranks(const Communicator& comm, const std::vector<BulkRun>& mine,
                         const std::function<BulkExtent(std::vector<BulkRun>)>& merge) {
  if (!comm.parallel()) return merge(mine);
  const char* at = reinterpret_cast<const char*>(mine.data());
  const Communicator::Bytes runs = comm.gather(Communicator::Bytes(at, at + mine.size() * sizeof(BulkRun)));
  BulkExtent bulk{0.0, 0.0};
  if (comm.rank() == 0) {
    std::vector<BulkRun> all(runs.size() / sizeof(BulkRun));
    std::memcpy(all.data(), runs.data(), all.size() * sizeof(BulkRun));
    bulk = merge(std::move(all));
  }
  comm.broadcast(bulk.begin), comm.broadcast(bulk.end);
  return bulk;
}

ProfileReduce profile_reduce(const Communicator& comm) {
  ProfileReduce r;
  r.max = [&comm](double* v, int n) { comm.max(v, n); };
  r.sum = [&comm](long* v, int n) { comm.sum(v, n); };
  r.bulk = [&comm](std::vector<BulkRun> mine, double gap) {
    return bulk_of_ranks(comm, mine, [gap](std::vector<BulkRun> all) { return bulk_of(std::move(all), gap); });
  };
  return r;
}

}  // namespace gransph
