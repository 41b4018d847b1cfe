#pragma once
// Input events of the viewer window, as GLFW delivers them, with their time: what
// `incise view --record` writes and `--replay` feeds back into the same handlers, so a
// replay drives the real window (tests run it under Xvfb).
//
// File format (JSON):
//   {"format": "incise-events", "version": 1, "window": [W, H],
//    "events": [{"t": 0.40, "type": "key", "key": "C", "action": "press", "mods": ["ctrl"]},
//               {"t": 0.50, "type": "cursor", "x": 200, "y": 180},
//               {"t": 0.55, "type": "button", "button": "left", "action": "press", "x": 200, "y": 180},
//               {"t": 0.90, "type": "scroll", "dx": 0, "dy": -1, "x": 200, "y": 180},
//               {"t": 1.00, "type": "wait_idle"}]}
// t: seconds since the case finished loading (the replay clock stops while the viewer
// prepares clip geometry, so a replay does not depend on the machine's speed);
// x, y: window pixels, y = 0 at the top; key: a GLFW key name ("A".."Z", "0".."9",
// "F1".."F12", "ESCAPE", "TAB", "SPACE", "DELETE", "LEFT_BRACKET", ...) or its GLFW code;
// "wait_idle": the replay waits until clip geometry is ready and a full-quality frame is
// on screen before the next event; "wait_refining": until a full-quality frame is partly
// drawn (some of its bands cast, not all), so the next events arrive during refinement.
#include <filesystem>
#include <string>
#include <vector>

namespace incise::viewer {

enum class EventType { Key, Button, Cursor, Scroll, WaitIdle, WaitRefining };

struct InputEvent {
  double t = 0.0;
  EventType type = EventType::Cursor;
  int key = 0;                // GLFW key code (Key)
  int button = 0;             // 0 left, 1 right, 2 middle (Button)
  int action = 1;             // 0 release, 1 press, 2 repeat (Key, Button)
  int mods = 0;               // GLFW_MOD_* bits
  double x = 0.0, y = 0.0;    // cursor position (Button, Cursor, Scroll)
  double dx = 0.0, dy = 0.0;  // scroll offsets
};

struct EventLog {
  int width = 0, height = 0;  // window size the events were recorded at (0: unknown)
  std::vector<InputEvent> events;
};

// Throws InputError naming the file and the field ("events[3].key") on bad input.
EventLog readEventLog(const std::filesystem::path& path);
EventLog parseEventLog(const std::string& json, const std::string& fileName);
std::string eventLogToJson(const EventLog& log);
void writeEventLog(const std::filesystem::path& path, const EventLog& log);  // atomic

// GLFW key names (without the "GLFW_KEY_" prefix) and back; -1 / "" when unknown.
int keyFromName(const std::string& name);
std::string keyName(int key);

}  // namespace incise::viewer
