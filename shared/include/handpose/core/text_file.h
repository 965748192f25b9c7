// Reading a whole text file (grids, rigs) with an error that names it.
#pragma once

#include <string>

namespace handpose {

// Throws InputError "<path>: cannot open the <what> file".
std::string ReadTextFile(const std::string& path, const std::string& what);

}  // namespace handpose
