// libFuzzer target: the case-file loader must answer any input with a CaseError or a valid Case
// (which then prints as TOML) — never a crash, a hang, another exception or undefined behaviour.
// Build and run: fuzz/run.sh [SECONDS]   (clang, -fsanitize=fuzzer,address,undefined)
#include <cstddef>
#include <cstdint>
#include <string>

#include "case/case.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gransph::Case c = gransph::load_case_from_string(text, "fuzz.toml");
    (void)gransph::to_toml(c);
  } catch (const gransph::CaseError&) {
    // the expected answer to bad input
  }
  // Any other exception escapes and libFuzzer reports it as a crash.
  return 0;
}
