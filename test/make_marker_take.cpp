// A synthetic marker take for the tool tests: `make_marker_take DIR` writes DIR/head.trc (100 Hz,
// 8 s: four head markers and five mouth markers, the mouth opening by the phones, the whole head
// turning and moving rigidly) and DIR/head.lab (its phones). Removing the head's motion leaves
// one degree of freedom, the opening.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {
struct Phone {
  double start, end;
  const char* label;
  double open;  // mouth opening at the phone's middle, 0..1
};
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_marker_take DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const char* labels[] = {"AA", "M", "IY", "P", "OW", "B", "EH", "F", "AE", "M", "UW", "P"};
  const double opens[] = {1.0, 0.0, 0.4, 0.0, 0.7, 0.0, 0.6, 0.2, 0.9, 0.0, 0.3, 0.0};
  std::vector<Phone> phones{{0, 0.5, "sil", 0}};
  double t = 0.5;
  for (int i = 0; t < 7.4; ++i) {
    const double d = 0.12 + 0.03 * ((i * 7) % 5);
    phones.push_back({t, t + d, labels[i % 12], opens[i % 12]});
    t += d;
  }
  phones.push_back({t, 8.0, "sil", 0});
  std::FILE* lab = std::fopen((dir + "/head.lab").c_str(), "w");
  if (!lab) return 1;
  for (const auto& p : phones) std::fprintf(lab, "%.3f %.3f %s\n", p.start, p.end, p.label);
  std::fclose(lab);

  auto opening = [&](double time) {  // cosine between the phone middles
    double prev_t = 0, prev_v = 0;
    for (const auto& p : phones) {
      const double mid = 0.5 * (p.start + p.end);
      if (time <= mid) {
        const double u = mid > prev_t ? (time - prev_t) / (mid - prev_t) : 1;
        return prev_v + (p.open - prev_v) * 0.5 * (1 - std::cos(M_PI * u));
      }
      prev_t = mid, prev_v = p.open;
    }
    return prev_v;
  };
  const char* names[] = {"LFHD", "RFHD",    "LBHD",    "RBHD", "ULip",
                         "LLip", "LCorner", "RCorner", "Chin"};
  const int markers = 9, frames = 800;
  std::FILE* trc = std::fopen((dir + "/head.trc").c_str(), "w");
  if (!trc) return 1;
  std::fprintf(trc, "PathFileType\t4\t(X/Y/Z)\thead.trc\n");
  std::fprintf(trc,
               "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
               "OrigDataStartFrame\tOrigNumFrames\n");
  std::fprintf(trc, "100.00\t100.00\t%d\t%d\tmm\t100.00\t1\t%d\n", frames, markers, frames);
  std::fprintf(trc, "Frame#\tTime");
  for (const char* n : names) std::fprintf(trc, "\t%s\t\t", n);
  std::fprintf(trc, "\n\t");
  for (int k = 1; k <= markers; ++k) std::fprintf(trc, "\tX%d\tY%d\tZ%d", k, k, k);
  std::fprintf(trc, "\n\n");
  for (int f = 0; f < frames; ++f) {
    const double time = f / 100.0, o = opening(time);
    const double face[9][3] = {{-60, 100, 80},
                               {60, 100, 80},
                               {-60, 100, -60},
                               {60, 100, -60},
                               {0, -20, 100},
                               {0, -40 - 10 * o, 98},
                               {-25 + 2 * o, -30 - 5 * o, 92},
                               {25 - 2 * o, -30 - 5 * o, 92},
                               {0, -80 - 12 * o, 85}};
    // the head: yaw, pitch, roll up to 12, 8, 5 degrees and a translation of tens of mm
    const double deg = M_PI / 180, yaw = 12 * deg * std::sin(2 * M_PI * 0.31 * time),
                 pitch = 8 * deg * std::sin(2 * M_PI * 0.47 * time + 1),
                 roll = 5 * deg * std::sin(2 * M_PI * 0.23 * time + 2);
    const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch),
                 cr = std::cos(roll), sr = std::sin(roll);
    const double r[3][3] = {{cy * cr + sy * sp * sr, -cy * sr + sy * sp * cr, sy * cp},
                            {cp * sr, cp * cr, -sp},
                            {-sy * cr + cy * sp * sr, sy * sr + cy * sp * cr, cy * cp}};
    const double s[3] = {30 * std::sin(0.7 * time), 20 * std::sin(0.5 * time + 0.3),
                         10 * std::sin(0.9 * time + 0.6)};
    std::fprintf(trc, "%d\t%.4f", f + 1, time);
    for (const auto& p : face)
      for (int a = 0; a < 3; ++a)
        std::fprintf(trc, "\t%.6f", r[a][0] * p[0] + r[a][1] * p[1] + r[a][2] * p[2] + s[a]);
    std::fprintf(trc, "\n");
  }
  std::fclose(trc);
  return 0;
}
