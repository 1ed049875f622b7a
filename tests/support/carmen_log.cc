// carmen_log.cc — Parsing CARMEN FLASER lines from plain or gzip-compressed logs.
#include "tests/support/carmen_log.h"

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <sys/stat.h>

#include "engine/common/angles.h"

namespace uavm::testing {

bool ReadCarmenLog(const std::string& path, std::vector<CarmenScan>* out, std::string* error) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) {
    *error = path + ": cannot open";
    return false;
  }
  std::string line;
  char buf[65536];
  int line_no = 0;
  double max_range = 0.0;
  std::vector<CarmenScan> scans;
  bool ok = true;
  while (ok && gzgets(f, buf, sizeof(buf))) {
    ++line_no;
    line = buf;
    if (line.rfind("FLASER ", 0) != 0) continue;
    std::istringstream in(line.substr(7));
    int n = 0;
    if (!(in >> n) || n <= 1 || n > 10000) {
      *error = path + ":" + std::to_string(line_no) + ": bad FLASER beam count";
      ok = false;
      break;
    }
    CarmenScan s;
    s.scan.ranges.resize(n);
    for (int i = 0; i < n && ok; ++i) {
      if (!(in >> s.scan.ranges[i])) {
        *error = path + ":" + std::to_string(line_no) + ": FLASER has fewer than " + std::to_string(n) + " ranges";
        ok = false;
      }
      if (ok) max_range = std::max(max_range, s.scan.ranges[i]);
    }
    double x, y, theta, ox, oy, ot;
    if (ok && !(in >> x >> y >> theta >> ox >> oy >> ot >> s.timestamp)) {
      *error = path + ":" + std::to_string(line_no) + ": FLASER lacks the pose and timestamp";
      ok = false;
    }
    if (!ok) break;
    s.scan.angle_min = -0.5 * kPi;
    s.scan.angle_increment = kPi / (n - 1);
    s.pose.position = Eigen::Vector3d(x, y, 0.0);
    s.pose.yaw = theta;
    scans.push_back(std::move(s));
  }
  gzclose(f);
  if (!ok) return false;
  const double inf = std::numeric_limits<double>::infinity();
  for (CarmenScan& s : scans)
    for (double& r : s.scan.ranges)
      if (r >= max_range - 0.01) r = inf;
  out->insert(out->end(), scans.begin(), scans.end());
  return true;
}

std::string RealScansDir() {
  const char* env = std::getenv("UAVM_REAL_SCANS");
  std::string dir = env ? env : std::string(UAVM_SOURCE_DIR) + "/../shared/data/real-scans";
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
  return dir;
}

}  // namespace uavm::testing
