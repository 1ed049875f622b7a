// campaign_report.h — What a campaign's results say: rates with intervals, per group, as HTML + JSON.
//
// The success rate of n runs is given with its 95 % Wilson score interval (not the normal
// approximation, which gives intervals outside [0, 1] and none at all for 0 or n
// successes): overall, per world class, per mode, per mission and per parameter set.
// Beside it per group: runs with a collision, false SAFE estimates, the closest approach
// and simulated time per mission, the mean explored fraction over the rooms the runs
// entered (results' explored_fractions); distributions of the clearance and of the chosen
// window's estimate error; every failure with its message and a link to its run's report.
//
// The HTML is one self-contained file (inline CSS and SVG; the only links are to the
// failures' reports, relative to it) that opens in any browser without a server. The JSON
// holds the same figures for scripts. A comparison puts two campaigns side by side group
// by group and lists the runs whose outcome changed between them (same key, other result).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace uavm::programs::campaign {

using Json = nlohmann::ordered_json;

struct Interval {
  double rate = 0.0, low = 0.0, high = 0.0;
};
// The 95 % Wilson score interval of `successes` out of `n` (n = 0: all zero).
Interval Wilson(int successes, int n);

// The figures of results (result lines of results.h) as JSON: "overall", "groups"
// {by -> [{name, runs, successes, rate, low, high, ...}]}, "distributions", "failures".
Json CampaignSummary(const std::vector<Json>& results, const std::string& title);

// DIR/campaign.html and DIR/campaign.json. False with the error when they cannot be written.
bool WriteCampaignReport(const std::vector<Json>& results, const std::string& title, const std::string& dir,
                         std::string* error);

// DIR/compare.html and DIR/compare.json: campaign A (before) beside B (after).
bool WriteComparison(const std::vector<Json>& a, const std::string& a_name, const std::vector<Json>& b,
                     const std::string& b_name, const std::string& dir, std::string* error);

}  // namespace uavm::programs::campaign
