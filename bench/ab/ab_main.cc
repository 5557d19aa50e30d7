// certigeo A/B timing driver (scripts/ab_sdp.sh): loads two builds of sdp/ (ab_entry.cc) and
// alternates them on one problem, A B B A A B ..., so that both see the same phases of a
// noisy host.  Prints each build's median time per solve and the median, quartiles and range
// of the per-round ratio B / A, and whether both builds took the same iterations to the same
// objective (a pure speed change should; a change of arithmetic may not).
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using RunFn = double (*)(const char*, int, int*, double*);

RunFn Load(const char* path) {
  void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    std::fprintf(stderr, "ab: cannot load %s: %s\n", path, dlerror());
    return nullptr;
  }
  auto fn = reinterpret_cast<RunFn>(dlsym(h, "certigeo_ab_run"));
  if (!fn) std::fprintf(stderr, "ab: %s has no certigeo_ab_run\n", path);
  return fn;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: ab A.so B.so PROBLEM [ROUNDS=40] [SECONDS_PER_TURN=0.05]\n");
    return 2;
  }
  const RunFn a = Load(argv[1]);
  const RunFn b = Load(argv[2]);
  if (!a || !b) return 2;
  const char* problem = argv[3];
  const int rounds = argc > 4 ? std::atoi(argv[4]) : 40;
  const double turn_s = argc > 5 ? std::atof(argv[5]) : 0.05;
  int it_a = 0, it_b = 0;
  double obj_a = 0.0, obj_b = 0.0;
  // Size a turn from one timed solve of A (after one untimed warm-up of each).
  if (a(problem, 1, &it_a, &obj_a) < 0.0 || b(problem, 1, &it_b, &obj_b) < 0.0) {
    std::fprintf(stderr, "ab: unknown problem %s\n", problem);
    return 2;
  }
  const double one = a(problem, 1, &it_a, &obj_a);
  const int count = std::max(1, static_cast<int>(turn_s / std::max(one, 1e-7)));
  std::vector<double> ta, tb, ratio;
  for (int r = 0; r < rounds; ++r) {
    double x = 0.0, y = 0.0;
    if (r % 2 == 0) {
      x = a(problem, count, &it_a, &obj_a);
      y = b(problem, count, &it_b, &obj_b);
    } else {
      y = b(problem, count, &it_b, &obj_b);
      x = a(problem, count, &it_a, &obj_a);
    }
    ta.push_back(x);
    tb.push_back(y);
    ratio.push_back(y / x);
  }
  std::printf("%s: %d rounds of %d solves per build\n", problem, rounds, count);
  std::printf("  A %.2f us/solve (median), %d iterations, objective %.12e\n",
              Quantile(ta, 0.5) * 1e6, it_a, obj_a);
  std::printf("  B %.2f us/solve (median), %d iterations, objective %.12e\n",
              Quantile(tb, 0.5) * 1e6, it_b, obj_b);
  std::printf("  B/A per round: median %.4f, quartiles %.4f..%.4f, range %.4f..%.4f\n",
              Quantile(ratio, 0.5), Quantile(ratio, 0.25), Quantile(ratio, 0.75),
              Quantile(ratio, 0.0), Quantile(ratio, 1.0));
  const bool same = it_a == it_b && obj_a == obj_b;
  std::printf("  same path: %s\n", same ? "yes (iterations and objective bit for bit)" : "no");
  return 0;
}
