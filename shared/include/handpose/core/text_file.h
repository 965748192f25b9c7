// Reading and writing a whole text file (grids, rigs) with an error that names it.
#pragma once

#include <string>

namespace handpose {

// Throws InputError "<path>: cannot open the <what> file".
std::string ReadTextFile(const std::string& path, const std::string& what);

// Writes `text` to <path>.partial and renames it over `path`: whole or not at
// all. Throws InputError when the file cannot be created, EnvironmentError
// (the .partial removed) when the disk takes less than all of it.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace handpose
