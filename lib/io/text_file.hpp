// Text outputs (CSV tables) written like every other output: to a temporary name, flushed and
// synced, then renamed into place, so that a reader never sees half a table.
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace gouge {

void write_text_file(const std::string& path, const std::string& text);
// The same for text that `body` writes to a stream.
void write_text_file(const std::string& path, const std::function<void(std::ostream&)>& body);

}  // namespace gouge
