#pragma once
// The output folder of a run, output/<case>/ with frames/ inside: made ready and tested for
// writing before the run starts.
#include <filesystem>
#include <string>

namespace gransph {

// A fresh run: refuses a folder holding an earlier run's output unless `overwrite` (then removes
// that output: run.json, the tables, the pvd, the checkpoints, frames/ and png/).
void prepare_output_folder(const std::filesystem::path& dir, const std::string& case_name, bool overwrite);

// A restart: keeps the folder; removes what a killed process left half-written (".name.tmpPID")
// and the frames numbered from `first_stale_frame` on (written after the checkpoint).
void reopen_output_folder(const std::filesystem::path& dir, const std::string& case_name, int first_stale_frame);

}  // namespace gransph
