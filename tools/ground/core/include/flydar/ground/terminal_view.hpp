#pragma once
// Text renderings of GroundState: a full screen (ANSI redraw on a terminal) and a compact status
// line (logs, pipes). Pure functions: the node decides when and where to print them.
#include <string>

#include "flydar/ground/view_model.hpp"

namespace flydar::ground {

struct ScreenInfo {
  std::string foxglove;        // e.g. "ws://127.0.0.1:8765, 1 client" (empty: off)
  std::string last_snapshot;   // e.g. "snapshots/snap-001 (map, trajectory)"
  bool color = true;           // ANSI colours (warn yellow, error and stale red)
  bool keys = true;            // show the key help line
};

// The whole screen, starting with "clear screen, cursor home" when `clear` is set.
std::string render_screen(const GroundState& state, const ScreenInfo& info, bool clear = true);
// One line without colours or a trailing newline.
std::string render_status_line(const GroundState& state);

}  // namespace flydar::ground
