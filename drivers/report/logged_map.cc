// logged_map.cc — Reading the exploration's map back from the mission log (see logged_map.h).
#include "drivers/report/logged_map.h"

#include <cstdio>

namespace uavm::report {

namespace {

constexpr const char* kRowPrefix = "map| ";

// "map: W x H cells of R m from (X0, Y0), ..." -> the map's header; false for any other line.
bool ParseHeader(const std::string& text, LoggedMap* m) {
  int w = 0, h = 0;
  double res = 0, x0 = 0, y0 = 0;
  if (std::sscanf(text.c_str(), "map: %d x %d cells of %lf m from (%lf, %lf)", &w, &h, &res, &x0, &y0) != 5) return false;
  if (w < 2 || h < 2 || w > 100000 || h > 100000 || !(res > 0) || !(res < 100)) return false;
  *m = LoggedMap{};
  m->cell = 2 * res;
  m->x0 = x0;
  m->y0 = y0;
  m->width = w / 2;   // the odd last column and southmost row are not in the log
  m->height = h / 2;
  // The northmost line covers cell rows h - 2 and h - 1: the characters' grid starts
  // (h % 2) rows above y0.
  m->y0 += (h % 2) * res;
  return true;
}

// The line without the log's "[   52.76] " time stamp.
std::string WithoutStamp(const std::string& text) {
  if (text.empty() || text[0] != '[') return text;
  const std::size_t end = text.find("] ");
  return end == std::string::npos ? text : text.substr(end + 2);
}

}  // namespace

LoggedMap LoggedMapFromEvents(const std::vector<Event>& events) {
  LoggedMap last, cur;
  bool reading = false;
  for (const Event& e : events) {
    if (e.kind != "log") continue;
    const std::string text = WithoutStamp(e.text);
    if (ParseHeader(text, &cur)) {
      reading = true;
      continue;
    }
    if (!reading) continue;
    if (text.compare(0, 5, kRowPrefix) != 0) {  // the map ended before its last row
      reading = false;
      continue;
    }
    std::string row = text.substr(5);
    row.resize(static_cast<std::size_t>(cur.width), ' ');  // trailing unknown cells may be cut
    cur.rows.push_back(row);
    if (static_cast<int>(cur.rows.size()) == cur.height) {
      last = cur;
      last.t = e.t;
      reading = false;
    }
  }
  if (last.rows.empty()) last.width = last.height = 0;
  return last;
}

}  // namespace uavm::report
