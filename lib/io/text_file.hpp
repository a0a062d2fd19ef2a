// Text outputs (CSV tables) written like every other output: to a temporary name, flushed and
// synced, then renamed into place, so that a reader never sees half a table.
#pragma once
#include <string>

namespace gouge {

void write_text_file(const std::string& path, const std::string& text);

}  // namespace gouge
