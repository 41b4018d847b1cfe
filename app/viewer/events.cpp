#include "app/viewer/events.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/error.h"
#include "io/image_write.h"

namespace incise::viewer {

namespace {

using nlohmann::json;

const std::map<std::string, int>& keyTable() {
  static const std::map<std::string, int> table = [] {
    std::map<std::string, int> t;
    for (char c = 'A'; c <= 'Z'; ++c) t[std::string(1, c)] = GLFW_KEY_A + (c - 'A');
    for (char c = '0'; c <= '9'; ++c) t[std::string(1, c)] = GLFW_KEY_0 + (c - '0');
    // (std::string("F").append(...): GCC 12 warns falsely (-Wrestrict) on "F" + to_string)
    for (int i = 1; i <= 12; ++i) t[std::string("F").append(std::to_string(i))] = GLFW_KEY_F1 + i - 1;
    for (int i = 0; i <= 9; ++i) t[std::string("KP_").append(std::to_string(i))] = GLFW_KEY_KP_0 + i;
    const std::pair<const char*, int> named[] = {
        {"SPACE", GLFW_KEY_SPACE},
        {"ESCAPE", GLFW_KEY_ESCAPE},
        {"ENTER", GLFW_KEY_ENTER},
        {"TAB", GLFW_KEY_TAB},
        {"BACKSPACE", GLFW_KEY_BACKSPACE},
        {"INSERT", GLFW_KEY_INSERT},
        {"DELETE", GLFW_KEY_DELETE},
        {"RIGHT", GLFW_KEY_RIGHT},
        {"LEFT", GLFW_KEY_LEFT},
        {"DOWN", GLFW_KEY_DOWN},
        {"UP", GLFW_KEY_UP},
        {"PAGE_UP", GLFW_KEY_PAGE_UP},
        {"PAGE_DOWN", GLFW_KEY_PAGE_DOWN},
        {"HOME", GLFW_KEY_HOME},
        {"END", GLFW_KEY_END},
        {"LEFT_BRACKET", GLFW_KEY_LEFT_BRACKET},
        {"RIGHT_BRACKET", GLFW_KEY_RIGHT_BRACKET},
        {"MINUS", GLFW_KEY_MINUS},
        {"EQUAL", GLFW_KEY_EQUAL},
        {"COMMA", GLFW_KEY_COMMA},
        {"PERIOD", GLFW_KEY_PERIOD},
        {"SLASH", GLFW_KEY_SLASH},
        {"SEMICOLON", GLFW_KEY_SEMICOLON},
        {"APOSTROPHE", GLFW_KEY_APOSTROPHE},
        {"BACKSLASH", GLFW_KEY_BACKSLASH},
        {"GRAVE_ACCENT", GLFW_KEY_GRAVE_ACCENT},
        {"KP_ADD", GLFW_KEY_KP_ADD},
        {"KP_SUBTRACT", GLFW_KEY_KP_SUBTRACT},
        {"LEFT_SHIFT", GLFW_KEY_LEFT_SHIFT},
        {"RIGHT_SHIFT", GLFW_KEY_RIGHT_SHIFT},
        {"LEFT_CONTROL", GLFW_KEY_LEFT_CONTROL},
        {"RIGHT_CONTROL", GLFW_KEY_RIGHT_CONTROL},
        {"LEFT_ALT", GLFW_KEY_LEFT_ALT},
        {"RIGHT_ALT", GLFW_KEY_RIGHT_ALT},
    };
    for (const auto& [n, k] : named) t[n] = k;
    return t;
  }();
  return table;
}

const char* typeName(EventType t) {
  switch (t) {
    case EventType::Key:
      return "key";
    case EventType::Button:
      return "button";
    case EventType::Cursor:
      return "cursor";
    case EventType::Scroll:
      return "scroll";
    case EventType::WaitIdle:
      return "wait_idle";
    case EventType::WaitRefining:
      return "wait_refining";
  }
  return "?";
}

const char* kButtons[] = {"left", "right", "middle"};
const char* kActions[] = {"release", "press", "repeat"};
const std::pair<const char*, int> kMods[] = {
    {"shift", GLFW_MOD_SHIFT}, {"ctrl", GLFW_MOD_CONTROL}, {"alt", GLFW_MOD_ALT}, {"super", GLFW_MOD_SUPER}};

}  // namespace

int keyFromName(const std::string& name) {
  const auto& t = keyTable();
  auto it = t.find(name);
  return it == t.end() ? -1 : it->second;
}

std::string keyName(int key) {
  for (const auto& [n, k] : keyTable())
    if (k == key) return n;
  return "";
}

EventLog parseEventLog(const std::string& text, const std::string& fileName) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(fileName, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(fileName, "", "expected a JSON object with \"events\"");
  if (j.value("format", std::string()) != "incise-events")
    throw InputError(fileName, "format", "expected \"incise-events\"");
  if (j.value("version", 0) != 1) throw InputError(fileName, "version", "expected 1");
  EventLog log;
  if (j.contains("window")) {
    const auto& w = j["window"];
    if (!w.is_array() || w.size() != 2 || !w[0].is_number_integer() || !w[1].is_number_integer() || w[0] <= 0 ||
        w[1] <= 0)
      throw InputError(fileName, "window", "expected [width, height] in pixels");
    log.width = w[0];
    log.height = w[1];
  }
  if (!j.contains("events") || !j["events"].is_array()) throw InputError(fileName, "events", "expected an array");
  double last = 0.0;
  for (size_t i = 0; i < j["events"].size(); ++i) {
    const json& e = j["events"][i];
    const std::string at = "events[" + std::to_string(i) + "]";
    if (!e.is_object()) throw InputError(fileName, at, "expected an object");
    auto number = [&](const char* f, double def) {
      if (!e.contains(f)) return def;
      if (!e[f].is_number()) throw InputError(fileName, at + "." + f, "expected a number");
      return e[f].get<double>();
    };
    InputEvent ev;
    ev.t = number("t", last);
    if (ev.t < last) throw InputError(fileName, at + ".t", "expected times in increasing order");
    last = ev.t;
    const std::string type = e.value("type", std::string());
    if (type == "key")
      ev.type = EventType::Key;
    else if (type == "button")
      ev.type = EventType::Button;
    else if (type == "cursor")
      ev.type = EventType::Cursor;
    else if (type == "scroll")
      ev.type = EventType::Scroll;
    else if (type == "wait_idle")
      ev.type = EventType::WaitIdle;
    else if (type == "wait_refining")
      ev.type = EventType::WaitRefining;
    else
      throw InputError(fileName, at + ".type",
                       "expected key, button, cursor, scroll, wait_idle or wait_refining, got '" + type + "'");
    ev.x = number("x", 0.0);
    ev.y = number("y", 0.0);
    ev.dx = number("dx", 0.0);
    ev.dy = number("dy", 0.0);
    if (e.contains("action")) {
      const std::string a = e["action"].is_string() ? e["action"].get<std::string>() : "";
      int found = -1;
      for (int k = 0; k < 3; ++k)
        if (a == kActions[k]) found = k;
      if (found < 0) throw InputError(fileName, at + ".action", "expected press, release or repeat");
      ev.action = found;
    }
    if (e.contains("mods")) {
      if (!e["mods"].is_array())
        throw InputError(fileName, at + ".mods", "expected an array of shift, ctrl, alt, super");
      for (const auto& m : e["mods"]) {
        bool ok = false;
        for (const auto& [n, bit] : kMods)
          if (m.is_string() && m.get<std::string>() == n) ev.mods |= bit, ok = true;
        if (!ok) throw InputError(fileName, at + ".mods", "expected shift, ctrl, alt or super");
      }
    }
    if (ev.type == EventType::Key) {
      if (!e.contains("key")) throw InputError(fileName, at + ".key", "missing");
      if (e["key"].is_number_integer())
        ev.key = e["key"];
      else if (e["key"].is_string())
        ev.key = keyFromName(e["key"].get<std::string>());
      else
        ev.key = -1;
      if (ev.key < 0)
        throw InputError(fileName, at + ".key", "expected a GLFW key name (\"A\", \"F1\", \"ESCAPE\", ...) or code");
    }
    if (ev.type == EventType::Button) {
      const std::string b = e.value("button", std::string("left"));
      int found = -1;
      for (int k = 0; k < 3; ++k)
        if (b == kButtons[k]) found = k;
      if (found < 0) throw InputError(fileName, at + ".button", "expected left, right or middle, got '" + b + "'");
      ev.button = found;
    }
    log.events.push_back(ev);
  }
  return log;
}

EventLog readEventLog(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the event file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseEventLog(ss.str(), path.string());
}

std::string eventLogToJson(const EventLog& log) {
  json j;
  j["format"] = "incise-events";
  j["version"] = 1;
  if (log.width > 0) j["window"] = {log.width, log.height};
  j["events"] = json::array();
  for (const auto& ev : log.events) {
    json e;
    e["t"] = std::round(ev.t * 1000.0) / 1000.0;
    e["type"] = typeName(ev.type);
    if (ev.type == EventType::Key) {
      const std::string n = keyName(ev.key);
      if (n.empty())
        e["key"] = ev.key;
      else
        e["key"] = n;
    }
    if (ev.type == EventType::Button) e["button"] = kButtons[ev.button < 0 || ev.button > 2 ? 0 : ev.button];
    if (ev.type == EventType::Key || ev.type == EventType::Button)
      e["action"] = kActions[ev.action < 0 || ev.action > 2 ? 1 : ev.action];
    if (ev.mods) {
      json m = json::array();
      for (const auto& [n, bit] : kMods)
        if (ev.mods & bit) m.push_back(n);
      e["mods"] = m;
    }
    if (ev.type == EventType::Button || ev.type == EventType::Cursor || ev.type == EventType::Scroll) {
      e["x"] = ev.x;
      e["y"] = ev.y;
    }
    if (ev.type == EventType::Scroll) {
      e["dx"] = ev.dx;
      e["dy"] = ev.dy;
    }
    j["events"].push_back(e);
  }
  return j.dump(1);
}

void writeEventLog(const std::filesystem::path& path, const EventLog& log) {
  const std::string s = eventLogToJson(log) + "\n";
  writeFileAtomically(path, std::vector<uint8_t>(s.begin(), s.end()));
}

}  // namespace incise::viewer
