// libFuzzer target for the hand model file reader, HandModel::load (hotrack/hand_model.h,
// src/model/hand_model_io.cc, with the guarded YAML reading of src/io/checked_yaml.cc and the
// spec's validation, src/model/hand_model.cc): the input is the whole of a model file (YAML,
// or JSON when it starts with '{'). Any bytes must give a parse error whose message starts
// with the file's path, or a model whose spec validates and which save() writes (as YAML and
// as JSON) and load() reads back to an equal spec — with no crash, stack overflow, leak,
// out-of-bounds access or undefined behaviour (ASan and UBSan).
//
// There is no parse-from-memory entry point for hand models, so each input is written to a
// scratch file (fuzz_support.h: under $TMPDIR, else /dev/shm; one per process) and loaded from
// there.
//
// Build (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DHOTRACK_FUZZ=ON ..., then
//   cmake --build <dir> --target hand_model_fuzz
//   <dir>/tests/hand_model_fuzz -max_total_time=300 -timeout=10 -max_len=16384 \
//       <scratch corpus dir> tests/fuzz/corpus/hand_model
// (the first directory collects new inputs; the committed seed corpus is only read).
// -timeout matters: this target found two inputs on which OpenCV 4.6's YAML parser loops
// forever (corpus/*/crash-yaml-parser-hang-*, refused since by io/checked_yaml.cc).
#include <hotrack/hand_model.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = hotrack_fuzz::scratchSubdir("hand");
  const std::string path = dir + "/hand.yaml";
  hotrack_fuzz::writeFile(path, data, size);

  const hotrack::Expected<hotrack::HandModel> model = hotrack::HandModel::load(path);
  if (!model.ok()) {
    if (model.status().code() != hotrack::StatusCode::kParseError)
      hotrack_fuzz::fail("an error other than a parse error", model.status().toString());
    if (!hotrack_fuzz::messageStartsWith(model.status(), path))
      hotrack_fuzz::fail("the error does not name the file", model.status().toString());
    return 0;
  }
  const hotrack::Status valid = model->spec().validate();
  if (!valid.ok()) hotrack_fuzz::fail("a loaded model's spec does not validate", valid.toString());
  // save → load gives an equal spec (hand_model.h), in both formats.
  for (const char* name : {"/saved.yaml", "/saved.json"}) {
    const std::string saved = dir + name;
    const hotrack::Status st = model->save(saved);
    if (!st.ok()) hotrack_fuzz::fail("a loaded model cannot be saved", st.toString());
    const hotrack::Expected<hotrack::HandModel> again = hotrack::HandModel::load(saved);
    if (!again.ok())
      hotrack_fuzz::fail("a saved model cannot be loaded back", again.status().toString());
    if (again->spec() != model->spec())
      hotrack_fuzz::fail("the spec changed on saving and loading back", saved);
  }
  return 0;
}
