#include "flydar/launch/line_splitter.hpp"

namespace flydar::launch {

void LineSplitter::emit(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  sink_(line);
}

void LineSplitter::feed(std::string_view bytes) {
  while (!bytes.empty()) {
    const std::size_t nl = bytes.find('\n');
    const std::size_t piece = nl == std::string_view::npos ? bytes.size() : nl;
    const std::size_t room = max_line_ - partial_.size();
    if (piece > room) {  // too long: cut at max_line
      partial_.append(bytes.substr(0, room));
      emit(partial_);
      partial_.clear();
      bytes.remove_prefix(room);
      continue;
    }
    partial_.append(bytes.substr(0, piece));
    if (nl == std::string_view::npos) return;
    emit(partial_);
    partial_.clear();
    bytes.remove_prefix(nl + 1);
  }
}

void LineSplitter::flush() {
  if (partial_.empty()) return;
  emit(partial_);
  partial_.clear();
}

}  // namespace flydar::launch
