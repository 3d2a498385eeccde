#pragma once
// Diagnostics over the ranks without gathering particles (docs/scaling.md, where each output is
// computed): what each rank measured of its own particles, combined.
#include <functional>
#include <vector>

#include "diagnostics/diagnostics.hpp"
#include "parallel/communicator.hpp"

namespace gransph {

// The bulk of every rank's runs along the bed (~24 bytes a run): gathered on rank 0, merged there
// by `merge` (bulk_of), the extent sent back to every rank.
BulkExtent bulk_of_ranks(const Communicator& comm, const std::vector<BulkRun>& mine,
                         const std::function<BulkExtent(std::vector<BulkRun>)>& merge);
// The deposit profile's reductions (diagnostics.hpp, ProfileReduce) over the ranks of `comm`.
ProfileReduce profile_reduce(const Communicator& comm);

}  // namespace gransph
