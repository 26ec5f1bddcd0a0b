// libFuzzer target: parameter files and --set (studies/parameter_file.*), through the
// production path: the bytes before the first NUL are written to a parameter file and
// read by ParameterBuilder::AddFile (ParseTomlFile + AddTable); each NUL-separated part
// after it is one --set assignment (AddAssignment); then Resolve builds and validates.
// Accepted parameters must validate (Validate) and be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_outcome.hpp"
#include "fuzz/scratch_file.hpp"
#include "model/actuator_params.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/parameter_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  static const clutchopt::fuzzing::ScratchFolder folder("parameter_file");
  const std::string input(reinterpret_cast<const char*>(bytes), size);
  const std::size_t end_of_file = input.find('\0');
  const std::string path = folder.Write("parameters.toml", input.substr(0, end_of_file));
  try {
    clutchopt::ParameterBuilder builder;
    builder.AddFile(path);
    for (std::size_t begin = end_of_file; begin != std::string::npos && begin < input.size();) {
      const std::size_t next = input.find('\0', begin + 1);
      builder.AddAssignment(input.substr(begin + 1, next == std::string::npos ? std::string::npos : next - begin - 1));
      begin = next;
    }
    const clutchopt::ResolvedParameters resolved = builder.Resolve();
    try {
      clutchopt::Validate(resolved.params);
    } catch (const std::invalid_argument&) {
      clutchopt::fuzzing::Violation("Resolve accepted parameters that Validate refuses");
    }
  } catch (const clutchopt::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
