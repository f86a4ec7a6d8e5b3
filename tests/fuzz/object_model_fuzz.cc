// libFuzzer target for the object model file reader (hotrack/object_model.h; the parser
// object_io::parseModelText in src/model/object_model_io.cc, with the guarded YAML reading of
// src/io/checked_yaml.cc): the input is the whole of a model file (YAML, or JSON when it starts
// with '{'). Each input is parsed from memory and also written to a scratch file (under $TMPDIR,
// else /dev/shm) and read with ObjectModel::load, and the two must agree: both a parse error
// with the same message, which starts with the file's path, or both a model — n_gaussians
// Gaussians with positive sigmas, and options that validate — which save() writes (as YAML and
// as JSON) and load() reads back equal. No crash, stack overflow, leak, out-of-bounds access or
// undefined behaviour (ASan and UBSan).
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target object_model_fuzz
//   <dir>/tests/object_model_fuzz -max_total_time=300 -timeout=10 -max_len=8192 \
//       <scratch corpus dir> tests/fuzz/corpus/object_model
// (the first directory collects new inputs; the committed seed corpus is only read).
#include <hotrack/object_model.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "model/object_model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = hotrack_fuzz::scratchSubdir("object");
  const std::string path = dir + "/object.yaml";
  hotrack_fuzz::writeFile(path, data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);

  const auto parsed = hotrack::object_io::parseModelText(text, path);
  const hotrack::Expected<hotrack::ObjectModel> model = hotrack::ObjectModel::load(path);
  if (parsed.ok() != model.ok())
    hotrack_fuzz::fail("parseModelText and load() disagree",
                       parsed.status().toString() + " / " + model.status().toString());
  if (!model.ok()) {
    if (model.status().code() != hotrack::StatusCode::kParseError)
      hotrack_fuzz::fail("an error other than a parse error", model.status().toString());
    if (!hotrack_fuzz::messageStartsWith(model.status(), path))
      hotrack_fuzz::fail("the error does not name the file", model.status().toString());
    if (model.status().message() != parsed.status().message())
      hotrack_fuzz::fail("parseModelText and load() give different errors",
                         parsed.status().toString() + " / " + model.status().toString());
    return 0;
  }
  if (model->gaussianCount() != parsed->options.n_gaussians || model->empty())
    hotrack_fuzz::fail("the model does not have n_gaussians Gaussians");
  for (const auto& g : model->localGaussians())
    if (!(g.sigma > 0) || !g.mean.allFinite()) hotrack_fuzz::fail("a Gaussian that is not usable");
  const hotrack::Status valid = model->fitOptions().validate();
  if (!valid.ok()) hotrack_fuzz::fail("a loaded model's options do not validate", valid.toString());
  // save() then load() gives back an equal model (object_model.h), in both formats.
  for (const char* name : {"/saved.yaml", "/saved.json"}) {
    const std::string saved = dir + name;
    const hotrack::Status st = model->save(saved);
    if (!st.ok()) hotrack_fuzz::fail("a loaded model cannot be saved", st.toString());
    const hotrack::Expected<hotrack::ObjectModel> again = hotrack::ObjectModel::load(saved);
    if (!again.ok())
      hotrack_fuzz::fail("a saved model cannot be loaded back", again.status().toString());
    if (*again != *model) hotrack_fuzz::fail("the model changed on saving and loading back", saved);
  }
  return 0;
}
