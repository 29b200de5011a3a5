// Slips per second of GooseEPM's athermal system (github.com/tdegeus/GooseEPM) under the
// protocol of `qmep bench engine`'s cycling row, for the side-by-side comparison that
// scripts/goose-compare.sh runs (docs/performance.md, "Against GooseEPM").
//
// The two models differ (GooseEPM: one scalar stress per block, thresholds redrawn from a
// normal law at each failure; qmep: the QMEP lattice of docs/model.md), so what is compared is
// the cost of one slip of an event-driven, weakest-first, quasistatic driver on an N×N periodic
// lattice with a dense Eshelby propagator: per slip, both update every block's stress and find
// the next block to fail. One thread; preparation (construction and the first relaxation) is
// not timed; the fastest of many 5 ms trials is reported, as qmep does.
//
//   driver N SECONDS   ->  one line: N slips seconds slips_per_second_best
#include <algorithm>
// GooseEPM's detail::amin/amax call min_element/max_element unqualified, which finds std's only
// through argument-dependent lookup on some xtensor versions; these make them visible on all.
using std::max_element;
using std::min_element;

#include <GooseEPM/System.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

// The Eshelby-like propagator of a periodic N×N lattice under imposed strain, as GooseEPM's own
// Python helper `elshelby_propagator(L, imposed="strain")` builds it (Rossi et al. 2022):
// Ĝ(q) = −4 a b / (a + b)² with a = 2 − 2 cos qx, b = 2 − 2 cos qy, zero on both axes, scaled,
// Ĝ(0) = −1, transformed back (a direct cosine DFT: Ĝ is real and even), then G(0, 0) = −1
// and mean(G) = −1 / N². Rows and columns are at the distances 0, 1, …, N/2, −N/2 + 1, …, −1.
static xt::xtensor<double, 2> eshelby(size_t n)
{
    const double pi = std::acos(-1.0);
    std::vector<double> gq(n * n, 0.0);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
            if (i == 0 || j == 0) {
                continue;
            }
            double a = 2 - 2 * std::cos(2 * pi * double(i) / double(n));
            double b = 2 - 2 * std::cos(2 * pi * double(j) / double(n));
            gq[i * n + j] = -4 * a * b / ((a + b) * (a + b));
            sum += gq[i * n + j];
        }
    }
    double g = -sum / double(n * n - 1);
    for (auto& v : gq) {
        v /= g;
    }
    gq[0] = -1;
    std::vector<double> cs(n * n);
    for (size_t k = 0; k < n; ++k) {
        for (size_t x = 0; x < n; ++x) {
            cs[k * n + x] = std::cos(2 * pi * double(k * x) / double(n));
        }
    }
    std::vector<double> half(n * n, 0.0); // half[x][j] = Σ_i cos(2π i x / n) Ĝ(i, j)
    for (size_t x = 0; x < n; ++x) {
        for (size_t i = 0; i < n; ++i) {
            for (size_t j = 0; j < n; ++j) {
                half[x * n + j] += cs[i * n + x] * gq[i * n + j];
            }
        }
    }
    xt::xtensor<double, 2> out = xt::empty<double>({n, n});
    for (size_t x = 0; x < n; ++x) {
        for (size_t y = 0; y < n; ++y) {
            double v = 0;
            for (size_t j = 0; j < n; ++j) {
                v += half[x * n + j] * cs[j * n + y];
            }
            out(x, y) = v / double(n * n);
        }
    }
    for (int it = 0; it < 10; ++it) {
        out -= (xt::sum(out)() - out(0, 0)) / double(out.size());
        out(0, 0) = -1;
    }
    return out;
}

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: driver N SECONDS\n");
        return 2;
    }
    size_t n = std::strtoul(argv[1], nullptr, 10);
    double budget = std::atof(argv[2]);
    if (n < 4 || n % 2 || budget <= 0) {
        std::fprintf(stderr, "driver: N must be even and at least 4, SECONDS positive\n");
        return 2;
    }
    xt::xtensor<ptrdiff_t, 1> d = xt::empty<ptrdiff_t>({n});
    for (size_t i = 0; i < n; ++i) {
        d(i) = i <= n / 2 ? ptrdiff_t(i) : ptrdiff_t(i) - ptrdiff_t(n);
    }
    xt::xtensor<double, 2> mean = xt::ones<double>({n, n});
    xt::xtensor<double, 2> sd = 0.3 * xt::ones<double>({n, n});
    GooseEPM::SystemAthermal sys(eshelby(n), d, d, mean, sd, 1);
    if (!sys.propogator_follows_conventions("strain")) {
        std::fprintf(stderr, "driver: the propagator breaks GooseEPM's conventions\n");
        return 1;
    }
    // A leg is n²/4 loading steps (a shift of the imposed shear to the next failure, then the
    // avalanche it sets off); a cycle is up one leg, down two, up one, as qmep's 0 → ε → −ε → 0.
    const size_t leg = n * n / 4;
    auto run = [&](int dir, size_t steps) {
        size_t slips = 0;
        for (size_t s = 0; s < steps; ++s) {
            sys.shiftImposedShear(dir);
            slips += sys.relaxWeakest();
        }
        return slips;
    };
    using clock = std::chrono::steady_clock;
    double spent = 0, best = 0;
    size_t total = 0;
    while (spent < budget) {
        auto t0 = clock::now();
        size_t slips = 0;
        double dt = 0;
        while (dt < 0.005) {
            slips += run(1, leg) + run(-1, 2 * leg) + run(1, leg);
            dt = std::chrono::duration<double>(clock::now() - t0).count();
        }
        spent += dt;
        total += slips;
        best = std::max(best, double(slips) / dt);
    }
    std::printf("%zu %zu %.3f %.0f\n", n, total, spent, best);
    return 0;
}
