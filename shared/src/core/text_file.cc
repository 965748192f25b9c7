#include "handpose/core/text_file.h"

#include <fstream>
#include <sstream>

#include "handpose/core/error.h"

namespace handpose {

std::string ReadTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the " + what + " file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace handpose
