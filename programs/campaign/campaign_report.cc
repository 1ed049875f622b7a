// campaign_report.cc — The campaign report and the comparison of two campaigns.
#include "programs/campaign/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace uavm::programs::campaign {

namespace {

constexpr double kZ = 1.959963984540054;  // the 97.5 % quantile of the normal distribution

double Num(const Json& j, const char* key, double def = NAN) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : def;
}
std::string Str(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}
bool Success(const Json& r) { return r.contains("success") && r["success"].is_boolean() && r["success"].get<bool>(); }

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double Mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
Json OrNull(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * 1e6) / 1e6;
}

// The figures of one group of runs.
Json GroupFigures(const std::string& name, const std::vector<const Json*>& runs) {
  int successes = 0, not_flown = 0, collision_runs = 0, false_safe_runs = 0;
  long collisions = 0, false_safe = 0;
  std::vector<double> clearance, sim_time, wall_time, cpu_time, room_fractions;
  int explored_runs = 0;
  for (const Json* r : runs) {
    if (r->contains("explored_fractions") && (*r)["explored_fractions"].is_array()) {
      explored_runs += !(*r)["explored_fractions"].empty();
      for (const Json& f : (*r)["explored_fractions"])
        if (f.is_number()) room_fractions.push_back(f.get<double>());
    }
    successes += Success(*r);
    not_flown += !(r->contains("flown") && (*r)["flown"].get<bool>());
    const double c = Num(*r, "collisions", 0);
    collisions += static_cast<long>(c);
    collision_runs += c > 0;
    const double f = Num(*r, "false_safe_estimates", 0);
    false_safe += static_cast<long>(f);
    false_safe_runs += f > 0;
    if (std::isfinite(Num(*r, "min_clearance_m"))) clearance.push_back(Num(*r, "min_clearance_m"));
    if (std::isfinite(Num(*r, "sim_time_s"))) sim_time.push_back(Num(*r, "sim_time_s"));
    if (r->contains("timing") && std::isfinite(Num((*r)["timing"], "wall_time_s")))
      wall_time.push_back(Num((*r)["timing"], "wall_time_s"));
    if (r->contains("timing") && std::isfinite(Num((*r)["timing"], "cpu_s"))) cpu_time.push_back(Num((*r)["timing"], "cpu_s"));
  }
  const int n = static_cast<int>(runs.size());
  const Interval w = Wilson(successes, n);
  Json g = Json::object();
  g["name"] = name;
  g["runs"] = n;
  g["successes"] = successes;
  g["rate"] = OrNull(w.rate);
  g["low"] = OrNull(w.low);
  g["high"] = OrNull(w.high);
  g["not_flown"] = not_flown;
  g["collision_runs"] = collision_runs;
  g["collisions"] = collisions;
  g["false_safe_runs"] = false_safe_runs;
  g["false_safe_estimates"] = false_safe;
  g["min_clearance_min_m"] = OrNull(clearance.empty() ? NAN : *std::min_element(clearance.begin(), clearance.end()));
  g["min_clearance_median_m"] = OrNull(Median(clearance));
  g["sim_time_mean_s"] = OrNull(Mean(sim_time));
  g["sim_time_median_s"] = OrNull(Median(sim_time));
  g["wall_time_mean_s"] = OrNull(Mean(wall_time));
  // CPU time of the run's process: missions per core-hour whatever else shared the machine.
  g["cpu_time_mean_s"] = OrNull(Mean(cpu_time));
  g["missions_per_core_hour"] = OrNull(cpu_time.empty() ? NAN : std::round(3600.0 / Mean(cpu_time)));
  // The rooms the runs entered: the mean of their explored fractions (issue 12: >= 95 %).
  g["explored_runs"] = explored_runs;
  g["explored_rooms"] = static_cast<int>(room_fractions.size());
  g["explored_fraction_mean"] = OrNull(Mean(room_fractions));
  g["explored_rooms_below_95"] =
      static_cast<int>(std::count_if(room_fractions.begin(), room_fractions.end(), [](double f) { return f < 0.95; }));
  return g;
}

// Counts of values in [edges[i], edges[i+1]); the last bin takes everything above.
Json Histogram(const std::vector<double>& values, const std::vector<double>& edges) {
  std::vector<int> counts(edges.size(), 0);
  for (double v : values) {
    std::size_t i = 0;
    while (i + 1 < edges.size() && v >= edges[i + 1]) ++i;
    ++counts[i];
  }
  Json h = Json::array();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    char label[64];
    if (i + 1 < edges.size())
      std::snprintf(label, sizeof label, "%g-%g", edges[i], edges[i + 1]);
    else
      std::snprintf(label, sizeof label, ">= %g", edges[i]);
    h.push_back({{"bin", label}, {"count", counts[i]}});
  }
  return h;
}

const std::vector<std::pair<std::string, std::string>> kGroupings = {
    {"world_class", "world class"}, {"mode", "mode"},         {"mission", "mission"},
    {"params_label", "parameters"}, {"footprint", "footprint"}, {"floors", "floors"}};

// The group of a run: a field of the result, or of a generated world's features
// (footprint, floors; "file" for world files).
std::string GroupOf(const Json& r, const std::string& key) {
  if (key != "footprint" && key != "floors") return Str(r, key.c_str());
  if (!r.contains("world_features") || !r["world_features"].is_object())
    return r.contains("world_seed") && r["world_seed"].is_number() ? "unknown" : "file";
  const Json& f = r["world_features"];
  if (key == "floors") return f.contains("floors") ? std::to_string(f["floors"].get<int>()) + " floor(s)" : "?";
  return Str(f, "footprint");
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
std::string Fmt(const Json& v, const char* format = "%.3g") {
  if (!v.is_number()) return "–";
  char b[48];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}
std::string Percent(const Json& g) {
  if (!g["rate"].is_number()) return "–";
  char b[96];
  std::snprintf(b, sizeof b, "%.1f %% <span class=\"ci\">[%.1f, %.1f]</span>", 100 * g["rate"].get<double>(),
                100 * g["low"].get<double>(), 100 * g["high"].get<double>());
  return b;
}

// A horizontal bar of the rate with its interval as a whisker, 0-100 %.
std::string RateBar(const Json& g) {
  if (!g["rate"].is_number()) return "";
  const double w = 160;
  char b[512];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"14\" role=\"img\">"
                "<rect x=\"0\" y=\"2\" width=\"%.0f\" height=\"10\" fill=\"#eee\"/>"
                "<rect x=\"0\" y=\"2\" width=\"%.1f\" height=\"10\" fill=\"#4a8\"/>"
                "<line x1=\"%.1f\" y1=\"7\" x2=\"%.1f\" y2=\"7\" stroke=\"#222\" stroke-width=\"1.5\"/></svg>",
                w, w, w * g["rate"].get<double>(), w * g["low"].get<double>(), w * g["high"].get<double>());
  return b;
}

std::string HistogramSvg(const Json& h, const std::string& unit) {
  int max = 1;
  for (const Json& b : h) max = std::max(max, b["count"].get<int>());
  const double bw = 44, height = 120;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << bw * static_cast<double>(h.size()) + 10 << "\" height=\""
    << height + 40 << "\" role=\"img\">";
  for (std::size_t i = 0; i < h.size(); ++i) {
    const int c = h[i]["count"].get<int>();
    const double bh = height * c / max, x = 5 + bw * static_cast<double>(i);
    s << "<rect x=\"" << x + 2 << "\" y=\"" << height - bh + 12 << "\" width=\"" << bw - 4 << "\" height=\"" << bh
      << "\" fill=\"#58a\"/>";
    s << "<text x=\"" << x + bw / 2 << "\" y=\"10\" font-size=\"10\" text-anchor=\"middle\">" << c << "</text>";
    s << "<text x=\"" << x + bw / 2 << "\" y=\"" << height + 26 << "\" font-size=\"9\" text-anchor=\"middle\">"
      << Escape(h[i]["bin"].get<std::string>()) << "</text>";
  }
  s << "<text x=\"5\" y=\"" << height + 38 << "\" font-size=\"9\">" << Escape(unit) << "</text></svg>";
  return s.str();
}

const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}"
    "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px;vertical-align:top}"
    "th{background:#f3f3f3}.ci{color:#666}.bad{color:#b00}.ok{color:#070}h2{margin-top:1.5em}"
    "td.msg{max-width:40em}";

// "97.3 % (12; 1)": the mean explored fraction over the rooms, how many, how many below 95 %.
std::string ExploredCell(const Json& g) {
  if (!g.contains("explored_fraction_mean") || !g["explored_fraction_mean"].is_number()) return "–";
  char b[96];
  std::snprintf(b, sizeof b, "%.1f %% (%d; %d)", 100 * g["explored_fraction_mean"].get<double>(),
                g["explored_rooms"].get<int>(), g["explored_rooms_below_95"].get<int>());
  return b;
}

std::string GroupTable(const Json& groups) {
  std::ostringstream s;
  s << "<table><tr><th>group</th><th>runs</th><th>successes</th><th>success rate [95 % CI]</th><th></th>"
       "<th>not flown</th><th>runs with collisions</th><th>false SAFE estimates (runs)</th>"
       "<th>min clearance [m] (min / median)</th><th>sim time per mission [s] (mean / median)</th>"
       "<th>wall time per mission [s]</th><th>CPU time per mission [s]</th><th>missions per core-hour</th>"
       "<th>explored fraction, mean over rooms (rooms; below 95 %)</th></tr>";
  for (const Json& g : groups)
    s << "<tr><td>" << Escape(g["name"].get<std::string>()) << "</td><td>" << g["runs"] << "</td><td>" << g["successes"]
      << "</td><td>" << Percent(g) << "</td><td>" << RateBar(g) << "</td><td>" << g["not_flown"] << "</td><td>"
      << g["collision_runs"] << "</td><td>" << g["false_safe_estimates"] << " (" << g["false_safe_runs"] << ")</td><td>"
      << Fmt(g["min_clearance_min_m"]) << " / " << Fmt(g["min_clearance_median_m"]) << "</td><td>"
      << Fmt(g["sim_time_mean_s"], "%.1f") << " / " << Fmt(g["sim_time_median_s"], "%.1f") << "</td><td>"
      << Fmt(g["wall_time_mean_s"], "%.2f") << "</td><td>" << Fmt(g["cpu_time_mean_s"], "%.2f") << "</td><td>"
      << Fmt(g["missions_per_core_hour"], "%.0f") << "</td><td>" << ExploredCell(g) << "</td></tr>";
  s << "</table>";
  return s.str();
}

std::string FailureTable(const Json& failures) {
  if (failures.empty()) return "<p>No failures.</p>";
  std::ostringstream s;
  s << "<table><tr><th>run</th><th>class</th><th>mode</th><th>seed</th><th>exit</th><th>message</th><th>report</th></tr>";
  for (const Json& f : failures) {
    const std::string report = Str(f, "report");
    s << "<tr><td>" << Escape(Str(f, "key")) << "</td><td>" << Escape(Str(f, "world_class")) << "</td><td>"
      << Escape(Str(f, "mode")) << "</td><td>" << f["seed"] << "</td><td>" << f["exit_code"] << "</td><td class=\"msg\">"
      << Escape(Str(f, "message")) << "</td><td>"
      << (report.empty() ? std::string("–") : "<a href=\"" + Escape(report) + "\">report</a>") << "</td></tr>";
  }
  s << "</table>";
  return s.str();
}

bool WriteFile(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  if (!f) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

std::string Page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>" + Escape(title) +
         "</title><style>" + kStyle + "</style></head>\n<body>\n" + body + "</body>\n</html>\n";
}

}  // namespace

Interval Wilson(int successes, int n) {
  if (n <= 0) return {};
  const double p = static_cast<double>(successes) / n, z2 = kZ * kZ, nn = static_cast<double>(n);
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = kZ * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Json CampaignSummary(const std::vector<Json>& results, const std::string& title) {
  Json s = Json::object();
  s["title"] = title;
  std::vector<const Json*> all;
  for (const Json& r : results) all.push_back(&r);
  s["overall"] = GroupFigures("all", all);
  Json groups = Json::object();
  for (const auto& [key, label] : kGroupings) {
    std::map<std::string, std::vector<const Json*>> by;
    for (const Json& r : results) by[GroupOf(r, key)].push_back(&r);
    Json list = Json::array();
    for (const auto& [name, runs] : by) list.push_back(GroupFigures(name, runs));
    groups[key] = list;
  }
  s["groups"] = groups;
  std::vector<double> clearance, position_error;
  for (const Json& r : results) {
    if (std::isfinite(Num(r, "min_clearance_m"))) clearance.push_back(Num(r, "min_clearance_m"));
    if (r.contains("window_errors") && r["window_errors"].is_array())
      for (const Json& w : r["window_errors"])
        if (std::isfinite(Num(w, "position_m"))) position_error.push_back(Num(w, "position_m"));
  }
  s["distributions"] = {
      {"min_clearance_m", Histogram(clearance, {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5})},
      {"window_position_error_m", Histogram(position_error, {0, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0})}};
  Json failures = Json::array();
  for (const Json& r : results)
    if (!Success(r)) {
      Json f = Json::object();
      for (const char* k : {"key", "world_class", "mode", "seed", "exit_code", "report"}) f[k] = r.contains(k) ? r[k] : nullptr;
      f["message"] = Str(r, "error").empty() ? r.value("message", Json(nullptr)) : r["error"];
      if (!f["message"].is_string()) f["message"] = "";
      failures.push_back(f);
    }
  s["failures"] = failures;
  return s;
}

bool WriteCampaignReport(const std::vector<Json>& results, const std::string& title, const std::string& dir,
                         std::string* error) {
  const Json s = CampaignSummary(results, title);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!WriteFile(dir + "/campaign.json", s.dump(2) + "\n", error)) return false;
  std::ostringstream b;
  b << "<h1>Campaign " << Escape(title) << "</h1>\n";
  b << "<h2>Overall</h2>" << GroupTable(Json::array({s["overall"]}));
  for (const auto& [key, label] : kGroupings)
    b << "<h2>By " << label << "</h2>" << GroupTable(s["groups"][key]);
  b << "<h2>Distributions</h2><p>Closest approach to a surface per run:</p>"
    << HistogramSvg(s["distributions"]["min_clearance_m"], "min clearance [m]")
    << "<p>Error of the chosen window's estimate (its centre from the true aperture), per cmd:use_window:</p>"
    << HistogramSvg(s["distributions"]["window_position_error_m"], "position error [m]");
  b << "<h2>Failures (" << s["failures"].size() << ")</h2>" << FailureTable(s["failures"]);
  b << "<p class=\"ci\">Rates with 95 % Wilson score intervals. Results: results.jsonl (one run a line).</p>\n";
  return WriteFile(dir + "/campaign.html", Page("Campaign " + title, b.str()), error);
}

bool WriteComparison(const std::vector<Json>& a, const std::string& a_name, const std::vector<Json>& b,
                     const std::string& b_name, const std::string& dir, std::string* error) {
  const Json sa = CampaignSummary(a, a_name), sb = CampaignSummary(b, b_name);
  Json cmp = Json::object();
  cmp["a"] = a_name;
  cmp["b"] = b_name;
  // Group by group, A's figures beside B's.
  const auto pair_groups = [&](const Json& ga, const Json& gb) {
    std::map<std::string, std::pair<Json, Json>> m;
    for (const Json& g : ga) m[g["name"].get<std::string>()].first = g;
    for (const Json& g : gb) m[g["name"].get<std::string>()].second = g;
    Json list = Json::array();
    for (const auto& [name, p] : m) list.push_back({{"name", name}, {"a", p.first}, {"b", p.second}});
    return list;
  };
  Json groups = Json::object();
  groups["overall"] = pair_groups(Json::array({sa["overall"]}), Json::array({sb["overall"]}));
  for (const auto& [key, label] : kGroupings) groups[key] = pair_groups(sa["groups"][key], sb["groups"][key]);
  cmp["groups"] = groups;
  // The runs both flew whose outcome differs.
  std::map<std::string, const Json*> in_a;
  for (const Json& r : a) in_a[Str(r, "key")] = &r;
  Json changed = Json::array();
  int common = 0;
  for (const Json& r : b) {
    auto it = in_a.find(Str(r, "key"));
    if (it == in_a.end()) continue;
    ++common;
    if (Success(*it->second) != Success(r))
      changed.push_back({{"key", Str(r, "key")}, {"a", Success(*it->second)}, {"b", Success(r)},
                         {"a_message", it->second->value("message", Json(nullptr))},
                         {"b_message", r.value("message", Json(nullptr))}});
  }
  cmp["common_runs"] = common;
  cmp["changed"] = changed;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!WriteFile(dir + "/compare.json", cmp.dump(2) + "\n", error)) return false;
  std::ostringstream h;
  h << "<h1>Campaign " << Escape(a_name) << " (A) beside " << Escape(b_name) << " (B)</h1>\n";
  const auto cell = [](const Json& g) {
    return g.is_object() ? std::to_string(g["successes"].get<int>()) + "/" + std::to_string(g["runs"].get<int>()) +
                               "</td><td>" + Percent(g) + " " + RateBar(g) + "</td><td>" +
                               std::to_string(g["collision_runs"].get<int>()) + "</td><td>" +
                               std::to_string(g["false_safe_estimates"].get<long>())
                         : std::string("–</td><td>–</td><td>–</td><td>–");
  };
  const auto table = [&](const Json& list) {
    std::ostringstream t;
    t << "<table><tr><th>group</th><th>A runs</th><th>A success [95 % CI]</th><th>A collisions</th>"
         "<th>A false SAFE</th><th>B runs</th><th>B success [95 % CI]</th><th>B collisions</th><th>B false SAFE</th>"
         "<th>change</th></tr>";
    for (const Json& g : list) {
      std::string delta = "–";
      if (g["a"].is_object() && g["b"].is_object() && g["a"]["rate"].is_number() && g["b"]["rate"].is_number()) {
        char d[32];
        std::snprintf(d, sizeof d, "%+.1f pp", 100 * (g["b"]["rate"].get<double>() - g["a"]["rate"].get<double>()));
        delta = d;
      }
      t << "<tr><td>" << Escape(g["name"].get<std::string>()) << "</td><td>" << cell(g["a"]) << "</td><td>"
        << cell(g["b"]) << "</td><td>" << delta << "</td></tr>";
    }
    t << "</table>";
    return t.str();
  };
  h << "<h2>Overall</h2>" << table(groups["overall"]);
  for (const auto& [key, label] : kGroupings) h << "<h2>By " << label << "</h2>" << table(groups[key]);
  h << "<h2>Runs whose outcome changed (" << changed.size() << " of " << common << " in both)</h2>";
  if (changed.empty()) {
    h << "<p>None.</p>";
  } else {
    h << "<table><tr><th>run</th><th>A</th><th>B</th><th>A message</th><th>B message</th></tr>";
    for (const Json& c : changed)
      h << "<tr><td>" << Escape(Str(c, "key")) << "</td><td class=\"" << (c["a"].get<bool>() ? "ok\">success" : "bad\">failure")
        << "</td><td class=\"" << (c["b"].get<bool>() ? "ok\">success" : "bad\">failure") << "</td><td>"
        << Escape(Str(c, "a_message")) << "</td><td>" << Escape(Str(c, "b_message")) << "</td></tr>";
    h << "</table>";
  }
  return WriteFile(dir + "/compare.html", Page("Comparison " + a_name + " / " + b_name, h.str()), error);
}

}  // namespace uavm::programs::campaign
