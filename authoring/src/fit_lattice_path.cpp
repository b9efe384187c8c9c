// By-example fitting: the lattice path (see fit_lattice_path.hpp).
#include "fit_lattice_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lcsn/fit/fit.hpp"
#include "lcsn/model.hpp"

namespace lcsn::fit::detail {

double pou(double t) {
    constexpr double kPi = 3.14159265358979323846;
    const double a = std::fabs(t);
    if (a <= 0.5 - kPouOverlap) return 1.0;
    if (a >= 0.5 + kPouOverlap) return 0.0;
    const double c = std::cos(0.5 * kPi * (a - 0.5 + kPouOverlap) / (2.0 * kPouOverlap));
    return c * c;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxOffset = 0.3;        // offsets searched, cells
constexpr double kOffsetStep = 0.05;      // search step, cells
constexpr int kMinOffsetCells = 4;        // cells needed to realign the tile and estimate the jitter
constexpr int kMaxOffsetCells = 64;       // cells measured at most
constexpr double kMinInsideFraction = 0.75;  // of a measured cell's samples inside the crop, at every offset
constexpr double kMaxRotation = 8.0 * kPi / 180.0;  // cell rotations searched, radians (each side)
constexpr int kRotationSteps = 4;          // steps each side (2 degrees), parabola for the sub-step

// Bilinear sample of a plane at pixel-centre coordinates (x, y) (pixel i has its centre at i + 0.5),
// clamped to the edge.
double sample(const Plane& p, double x, double y) {
    x = std::clamp(x - 0.5, 0.0, double(p.width - 1));
    y = std::clamp(y - 0.5, 0.0, double(p.height - 1));
    const int x0 = std::min(static_cast<int>(x), p.width - 2 < 0 ? 0 : p.width - 2);
    const int y0 = std::min(static_cast<int>(y), p.height - 2 < 0 ? 0 : p.height - 2);
    const int x1 = std::min(x0 + 1, p.width - 1), y1 = std::min(y0 + 1, p.height - 1);
    const double fx = x - x0, fy = y - y0;
    return (1 - fx) * (1 - fy) * p(x0, y0) + fx * (1 - fy) * p(x1, y0) + (1 - fx) * fy * p(x0, y1) +
           fx * fy * p(x1, y1);
}

// Periodic bilinear sample of a tile at lattice coordinates (u, v) (sample (i, j) at ((i + 0.5) / tu, ...)).
double tile_at(const Plane& t, double u, double v) {
    const double x = u * t.width - 0.5, y = v * t.height - 0.5;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    return (1 - fx) * (1 - fy) * t.wrapped(x0, y0) + fx * (1 - fy) * t.wrapped(x0 + 1, y0) +
           (1 - fx) * fy * t.wrapped(x0, y0 + 1) + fx * fy * t.wrapped(x0 + 1, y0 + 1);
}

bool inside(const Plane& p, glm::dvec2 x) { return x.x >= 0.5 && x.y >= 0.5 && x.x <= p.width - 0.5 && x.y <= p.height - 0.5; }

// Range of lattice cells that can meet the crop.
void cell_range(const LatticeModel& lm, int w, int h, int& n0, int& n1, int& m0, int& m1) {
    double ulo = 1e30, uhi = -1e30, vlo = 1e30, vhi = -1e30;
    for (int c = 0; c < 4; ++c) {
        const glm::dvec2 x((c & 1) ? w : 0, (c & 2) ? h : 0);
        const glm::dvec2 g = lm.Linv * (x - lm.origin);
        ulo = std::min(ulo, g.x);
        uhi = std::max(uhi, g.x);
        vlo = std::min(vlo, g.y);
        vhi = std::max(vhi, g.y);
    }
    n0 = static_cast<int>(std::floor(ulo)) - 1;
    n1 = static_cast<int>(std::ceil(uhi)) + 1;
    m0 = static_cast<int>(std::floor(vlo)) - 1;
    m1 = static_cast<int>(std::ceil(vhi)) + 1;
}

// Mean tile over every cell sample inside the crop; cells listed with offsets when given.
Plane average_tile(const Plane& ex, const LatticeModel& lm, const std::vector<glm::ivec2>* idx,
                   const std::vector<glm::dvec2>* off, int* cells_used) {
    Plane sum(lm.tu, lm.tv, 0.f);
    std::vector<int> count(sum.size(), 0);
    const auto add_cell = [&](int n, int m, glm::dvec2 d) {
        bool any = false;
        for (int j = 0; j < lm.tv; ++j)
            for (int i = 0; i < lm.tu; ++i) {
                const glm::dvec2 g(n + (i + 0.5) / lm.tu + d.x, m + (j + 0.5) / lm.tv + d.y);
                const glm::dvec2 x = lm.origin + lm.L * g;
                if (!inside(ex, x)) continue;
                sum(i, j) += static_cast<float>(sample(ex, x.x, x.y));
                ++count[size_t(j) * lm.tu + i];
                any = true;
            }
        return any;
    };
    int used = 0;
    if (idx) {
        for (size_t k = 0; k < idx->size(); ++k) used += add_cell((*idx)[k].x, (*idx)[k].y, (*off)[k]);
    } else {
        int n0, n1, m0, m1;
        cell_range(lm, ex.width, ex.height, n0, n1, m0, m1);
        for (int m = m0; m <= m1; ++m)
            for (int n = n0; n <= n1; ++n) used += add_cell(n, m, {0.0, 0.0});
    }
    double s = 0.0;
    for (size_t k = 0; k < sum.size(); ++k) {
        sum.v[k] = count[k] ? sum.v[k] / float(count[k]) : 0.f;
        s += sum.v[k];
    }
    const float m = static_cast<float>(s / double(sum.size()));
    for (float& v : sum.v) v -= m;
    if (cells_used) *cells_used = used;
    return sum;
}

// Offset of cell (n, m) against the tile: the minimum over a grid of offsets of the sum of squared
// differences, refined by a parabola along each axis.
glm::dvec2 cell_offset(const Plane& ex, double mu, const Plane& tile, const LatticeModel& lm, int n, int m) {
    const int K = static_cast<int>(std::lround(kMaxOffset / kOffsetStep));
    const int S = 2 * K + 1;
    std::vector<double> ssd(size_t(S) * S, 0.0);
    for (int q = 0; q < S; ++q)
        for (int p = 0; p < S; ++p) {
            const glm::dvec2 d((p - K) * kOffsetStep, (q - K) * kOffsetStep);
            double e = 0.0;
            int used = 0;
            for (int j = 0; j < lm.tv; ++j)
                for (int i = 0; i < lm.tu; ++i) {
                    const glm::dvec2 g(n + (i + 0.5) / lm.tu + d.x, m + (j + 0.5) / lm.tv + d.y);
                    const glm::dvec2 x = lm.origin + lm.L * g;
                    if (!inside(ex, x)) continue;
                    const double r = sample(ex, x.x, x.y) - mu - tile(i, j);
                    e += r * r;
                    ++used;
                }
            // The mean over the samples inside the crop; too few inside: not a candidate.
            ssd[size_t(q) * S + p] = 2 * used >= lm.tu * lm.tv ? e / used : std::numeric_limits<double>::infinity();
        }
    const size_t best = size_t(std::min_element(ssd.begin(), ssd.end()) - ssd.begin());
    const int bp = int(best % S), bq = int(best / S);
    const auto para = [](double l, double c, double r) {
        const double d = l - 2.0 * c + r;
        return std::isfinite(d) && d > 0.0 ? std::clamp(0.5 * (l - r) / d, -0.5, 0.5) : 0.0;
    };
    double fp = 0.0, fq = 0.0;
    if (bp > 0 && bp < S - 1) fp = para(ssd[size_t(bq) * S + bp - 1], ssd[best], ssd[size_t(bq) * S + bp + 1]);
    if (bq > 0 && bq < S - 1) fq = para(ssd[size_t(bq - 1) * S + bp], ssd[best], ssd[size_t(bq + 1) * S + bp]);
    return {(bp - K + fp) * kOffsetStep, (bq - K + fq) * kOffsetStep};
}

// Lattice coordinates of tile sample (i, j) of cell (n, m), displaced by `off` and rotated by `phi` about
// lm.rotation_centre (the element's centroid).
glm::dvec2 cell_sample(const LatticeModel& lm, int n, int m, glm::dvec2 off, double phi, int i, int j) {
    const glm::dvec2 o = lm.rotation_centre;
    const glm::dvec2 u((i + 0.5) / lm.tu - o.x, (j + 0.5) / lm.tv - o.y);
    const double c = std::cos(phi), sn = std::sin(phi);
    return {n + off.x + o.x + c * u.x - sn * u.y, m + off.y + o.y + sn * u.x + c * u.y};
}

// The centroid of the tile's bright element around the kernel's centre: the tile's positive part,
// squared, within 0.35 cell of the centre (periodic). The kernel's centre is only the brightest point of
// the smoothed tile, which can lie anywhere along a bar; a rotation about it would also move the bar
// away from the offset already measured.
glm::dvec2 element_centroid(const Plane& tile, const LatticeModel& lm) {
    glm::dvec2 s(0.0);
    double sw = 0.0;
    for (int j = 0; j < lm.tv; ++j)
        for (int i = 0; i < lm.tu; ++i) {
            glm::dvec2 d((i + 0.5) / lm.tu - lm.centre.x, (j + 0.5) / lm.tv - lm.centre.y);
            d -= glm::floor(d + 0.5);  // periodic, in [-0.5, 0.5)
            if (std::fabs(d.x) > 0.35 || std::fabs(d.y) > 0.35) continue;
            const double v = std::max(0.0, double(tile(i, j)));
            s += v * v * d;
            sw += v * v;
        }
    return sw > 0.0 ? lm.centre + s / sw : lm.centre;
}

// Rotation of cell (n, m), already displaced by `off`, against the tile: the cell's samples taken at
// o + R(phi) (u - o) about the element's centroid o (lattice coordinates, the frame the model's impulse
// rotation acts in), the phi within +-kMaxRotation whose mean squared difference over the samples inside
// the crop is least, refined by a parabola.
double cell_rotation(const Plane& ex, double mu, const Plane& tile, const LatticeModel& lm, int n, int m, glm::dvec2 off) {
    const int S = 2 * kRotationSteps + 1;
    std::vector<double> ssd(S, std::numeric_limits<double>::infinity());
    for (int k = 0; k < S; ++k) {
        const double phi = (k - kRotationSteps) * kMaxRotation / kRotationSteps;
        double e = 0.0;
        int used = 0;
        for (int j = 0; j < lm.tv; ++j)
            for (int i = 0; i < lm.tu; ++i) {
                const glm::dvec2 x = lm.origin + lm.L * cell_sample(lm, n, m, off, phi, i, j);
                if (!inside(ex, x)) continue;
                const double r = sample(ex, x.x, x.y) - mu - tile(i, j);
                e += r * r;
                ++used;
            }
        if (2 * used >= lm.tu * lm.tv) ssd[size_t(k)] = e / used;
    }
    const int best = int(std::min_element(ssd.begin(), ssd.end()) - ssd.begin());
    double f = 0.0;
    if (best > 0 && best < S - 1) {
        const double l = ssd[size_t(best - 1)], cc = ssd[size_t(best)], r = ssd[size_t(best + 1)];
        const double d = l - 2.0 * cc + r;
        if (std::isfinite(d) && d > 0.0) f = std::clamp(0.5 * (l - r) / d, -0.5, 0.5);
    }
    return (best - kRotationSteps + f) * kMaxRotation / kRotationSteps;
}

}  // namespace

bool plan_lattice(const Plane& ex, const Lattice& lat, double unit_px, LatticeModel& lm, std::string& reason) {
    std::ostringstream why;
    const glm::dvec2 a = lat.a, b = lat.b;
    const double la = glm::length(a), lb = glm::length(b);
    const double det = a.x * b.y - a.y * b.x;
    if (!lat.found) {
        reason = "no lattice: " + lat.reason;
        return false;
    }
    if (!(la >= kLatticeMinPeriod && lb >= kLatticeMinPeriod) || !(std::fabs(det) >= 0.2 * la * lb)) {
        why << "degenerate lattice (period vectors (" << a.x << ", " << a.y << ") and (" << b.x << ", " << b.y
            << ") px); expected two independent periods of at least " << kLatticeMinPeriod << " px";
        reason = why.str();
        return false;
    }
    // At least kLatticeMinPeriods x kLatticeMinPeriods cells: the parallelogram spanned by k a, k b fits.
    const double k = kLatticeMinPeriods;
    const double bw = k * (std::fabs(a.x) + std::fabs(b.x)), bh = k * (std::fabs(a.y) + std::fabs(b.y));
    if (bw > ex.width || bh > ex.height) {
        why << "too few periods: the " << ex.width << "x" << ex.height << " crop holds fewer than "
            << kLatticeMinPeriods << " x " << kLatticeMinPeriods << " cells of the lattice (" << a.x << ", " << a.y
            << "), (" << b.x << ", " << b.y << ") px; expected an example of at least " << std::ceil(bw) << "x"
            << std::ceil(bh);
        reason = why.str();
        return false;
    }
    lm.L = glm::dmat2(a, b);
    lm.Linv = glm::inverse(lm.L);
    // The integer lattice: period vectors N M^-1 (texture units) closest to (a, b) / unit_px, entries of M
    // within +-kMaxLatticeEntry.
    {
        const glm::dmat2 T = lm.L / unit_px;
        const glm::dmat2 Tinv = glm::inverse(T);
        double best = 1e30;
        for (int N = 1; N <= 65536; ++N) {
            const glm::dmat2 Mf = Tinv * double(N);
            const double mx = std::max({std::fabs(Mf[0][0]), std::fabs(Mf[0][1]), std::fabs(Mf[1][0]), std::fabs(Mf[1][1])});
            if (mx > limits::kMaxLatticeEntry + 0.5) break;
            // glm is column-major: Mf[col][row]; the model's M is row-major.
            const std::array<int, 4> M{int(std::lround(Mf[0][0])), int(std::lround(Mf[1][0])),
                                       int(std::lround(Mf[0][1])), int(std::lround(Mf[1][1]))};
            if (std::abs(M[0]) > limits::kMaxLatticeEntry || std::abs(M[1]) > limits::kMaxLatticeEntry ||
                std::abs(M[2]) > limits::kMaxLatticeEntry || std::abs(M[3]) > limits::kMaxLatticeEntry)
                continue;
            if (M[0] * M[3] - M[1] * M[2] == 0) continue;
            const glm::dmat2 Mi{double(M[0]), double(M[2]), double(M[1]), double(M[3])};
            const glm::dmat2 Le = glm::inverse(Mi) * (double(N) * unit_px);
            const double err = std::max(glm::length(Le[0] - a) / la, glm::length(Le[1] - b) / lb);
            if (err < best - 1e-12) {
                best = err;
                lm.N = N;
                lm.M = M;
            }
        }
        lm.basis_error = best;
        if (!(best <= kLatticeMaxBasisError)) {
            why << "the lattice (" << a.x << ", " << a.y << "), (" << b.x << ", " << b.y
                << ") px has no integer lattice matrix with entries within +-" << limits::kMaxLatticeEntry
                << " closer than " << best * 100 << " %; expected " << kLatticeMaxBasisError * 100 << " %";
            reason = why.str();
            return false;
        }
    }
    lm.origin = {0.0, 0.0};
    lm.tu = std::max(8, static_cast<int>(std::ceil(la)));
    lm.tv = std::max(8, static_cast<int>(std::ceil(lb)));
    const double mu = mean(ex);
    Plane tile0 = average_tile(ex, lm, nullptr, nullptr, &lm.cells);
    // Cells measured: those that keep at least kMinInsideFraction of their samples inside the crop at
    // every offset searched (the offset search compares the samples inside only). Cells cut by the crop's
    // edge count too: on a small photo the interior holds few whole cells (burlap, 96 px: 6 of 28).
    int n0, n1, m0, m1;
    cell_range(lm, ex.width, ex.height, n0, n1, m0, m1);
    lm.cell_index.clear();
    lm.cell_offset.clear();
    for (int m = m0; m <= m1; ++m)
        for (int n = n0; n <= n1; ++n) {
            bool ok = true;
            for (int c = 0; c < 4 && ok; ++c) {
                const glm::dvec2 d((c & 1) ? kMaxOffset : -kMaxOffset, (c & 2) ? kMaxOffset : -kMaxOffset);
                int in = 0;
                for (int j = 0; j < lm.tv; ++j)
                    for (int i = 0; i < lm.tu; ++i)
                        in += inside(ex, lm.origin + lm.L * glm::dvec2(n + (i + 0.5) / lm.tu + d.x, m + (j + 0.5) / lm.tv + d.y));
                ok = in >= kMinInsideFraction * lm.tu * lm.tv;
            }
            if (ok) lm.cell_index.push_back({n, m});
        }
    // At most kMaxOffsetCells, spread evenly over the crop (a 512 x 512 wall of 16 px bricks has ~900).
    if (lm.cell_index.size() > size_t(kMaxOffsetCells)) {
        std::vector<glm::ivec2> keep;
        for (int k = 0; k < kMaxOffsetCells; ++k)
            keep.push_back(lm.cell_index[size_t(k) * lm.cell_index.size() / kMaxOffsetCells]);
        lm.cell_index = std::move(keep);
    }
    lm.jitter = 0.0;
    if (lm.cell_index.size() >= size_t(kMinOffsetCells)) {
        glm::dvec2 sum(0.0);
        for (const glm::ivec2& c : lm.cell_index) {
            lm.cell_offset.push_back(cell_offset(ex, mu, tile0, lm, c.x, c.y));
            sum += lm.cell_offset.back();
        }
        const glm::dvec2 mo = sum / double(lm.cell_offset.size());
        double vu = 0.0, vv = 0.0;
        for (glm::dvec2& d : lm.cell_offset) {
            d -= mo;
            vu += d.x * d.x;
            vv += d.y * d.y;
        }
        const double n = double(lm.cell_offset.size());
        // Uniform jitter j in a cell: variance j^2 / 12 per axis.
        lm.jitter = std::clamp(std::sqrt(12.0 * 0.5 * (vu + vv) / n), 0.0, 1.0);
    } else {
        lm.cell_index.clear();
    }
    // Tile variants by the cells' mean brightness (aligned samples).
    lm.variants = 1;
    lm.cell_variant.assign(lm.cell_index.size(), 0);
    const int K = std::min<int>(kLatticeVariants, static_cast<int>(lm.cell_index.size()) / kMinOffsetCells);
    if (K >= 2) {
        std::vector<std::pair<double, size_t>> bright;
        for (size_t c = 0; c < lm.cell_index.size(); ++c) {
            double s = 0.0;
            int in = 0;
            for (int j = 0; j < lm.tv; ++j)
                for (int i = 0; i < lm.tu; ++i) {
                    const glm::dvec2 g(lm.cell_index[c].x + (i + 0.5) / lm.tu + lm.cell_offset[c].x,
                                       lm.cell_index[c].y + (j + 0.5) / lm.tv + lm.cell_offset[c].y);
                    const glm::dvec2 x = lm.origin + lm.L * g;
                    if (!inside(ex, x)) continue;
                    s += sample(ex, x.x, x.y);
                    ++in;
                }
            bright.push_back({in ? s / in : 0.0, c});  // the mean over the samples inside the crop
        }
        std::stable_sort(bright.begin(), bright.end());
        for (size_t r = 0; r < bright.size(); ++r) lm.cell_variant[bright[r].second] = int(r * size_t(K) / bright.size());
        lm.variants = K;
    }
    // The kernel's cell centre: where the (realigned) tile, smoothed, is largest, so that the brightest
    // element sits in the middle of the kernel's window rather than across its ramps.
    const Plane tile = mean_tile(ex, lm);
    double bestv = -1e30;
    for (int j = 0; j < lm.tv; ++j)
        for (int i = 0; i < lm.tu; ++i) {
            double s = 0.0;
            for (int dj = -2; dj <= 2; ++dj)
                for (int di = -2; di <= 2; ++di) s += tile.wrapped(i + di, j + dj);
            if (s > bestv) {
                bestv = s;
                lm.centre = {(i + 0.5) / lm.tu, (j + 0.5) / lm.tv};
            }
        }
    // Rotation spread: each measured cell's rotation against the realigned mean tile, about the element's
    // centroid. Uniform rotation in [-w, w] has variance w^2 / 3. (Measuring again against a tile averaged
    // with these rotations undone made the bars of FitLattice.RotationSpreadOfTheCellsIsMeasured worse:
    // worst cell 0.49 against 0.13 degrees.) The synthesis rotates each kernel about its impulse, at the
    // kernel's centre, a fraction of a cell from the centroid: there a rotation also moves the element a
    // little (phi times that distance).
    lm.cell_rotation.clear();
    lm.rotation_spread = 0.0;
    if (lm.cell_index.size() >= size_t(kMinOffsetCells)) {
        lm.rotation_centre = element_centroid(tile, lm);
        double sum = 0.0;
        for (size_t c = 0; c < lm.cell_index.size(); ++c) {
            lm.cell_rotation.push_back(cell_rotation(ex, mu, tile, lm, lm.cell_index[c].x, lm.cell_index[c].y, lm.cell_offset[c]));
            sum += lm.cell_rotation.back();
        }
        const double mr = sum / double(lm.cell_rotation.size());
        double v = 0.0;
        for (double& r : lm.cell_rotation) {
            r -= mr;
            v += r * r;
        }
        lm.rotation_spread = std::min(std::sqrt(3.0 * v / double(lm.cell_rotation.size())), kMaxRotation);
    }
    reason = "lattice";
    return true;
}

Plane mean_tile(const Plane& ex, const LatticeModel& lm) {
    if (lm.cell_index.size() >= size_t(kMinOffsetCells))
        return average_tile(ex, lm, &lm.cell_index, &lm.cell_offset, nullptr);
    return average_tile(ex, lm, nullptr, nullptr, nullptr);
}

std::vector<Plane> variant_tiles(const Plane& ex, const LatticeModel& lm) {
    std::vector<Plane> out;
    if (lm.variants < 2) {
        out.push_back(mean_tile(ex, lm));
        return out;
    }
    std::vector<double> means;
    for (int k = 0; k < lm.variants; ++k) {
        std::vector<glm::ivec2> idx;
        std::vector<glm::dvec2> off;
        for (size_t c = 0; c < lm.cell_index.size(); ++c)
            if (lm.cell_variant[c] == k) {
                idx.push_back(lm.cell_index[c]);
                off.push_back(lm.cell_offset[c]);
            }
        // average_tile removes the tile's mean; put it back, then remove the variants' common mean.
        // The samples inside the crop only (a measured cell may be cut by the crop's edge).
        Plane sum(lm.tu, lm.tv, 0.f);
        std::vector<int> count(sum.size(), 0);
        double tot = 0.0;
        int n = 0;
        for (size_t c = 0; c < idx.size(); ++c)
            for (int j = 0; j < lm.tv; ++j)
                for (int i = 0; i < lm.tu; ++i) {
                    const glm::dvec2 g(idx[c].x + (i + 0.5) / lm.tu + off[c].x, idx[c].y + (j + 0.5) / lm.tv + off[c].y);
                    const glm::dvec2 x = lm.origin + lm.L * g;
                    if (!inside(ex, x)) continue;
                    const double v = sample(ex, x.x, x.y);
                    sum(i, j) += static_cast<float>(v);
                    ++count[size_t(j) * lm.tu + i];
                    tot += v;
                    ++n;
                }
        const double tm = n ? tot / n : 0.0;
        for (size_t k = 0; k < sum.size(); ++k) sum.v[k] = count[k] ? sum.v[k] / float(count[k]) : static_cast<float>(tm);
        means.push_back(tm);
        out.push_back(std::move(sum));
    }
    double m = 0.0;
    for (double v : means) m += v;
    m /= double(means.size());
    for (Plane& t : out)
        for (float& v : t.v) v = static_cast<float>(v - m);
    return out;
}

Plane variant_image(const std::vector<Plane>& tiles, const Plane& mean, const LatticeModel& lm, int w, int h) {
    // Each cell (n, m) as the synthesis draws it: its tile (its variant's, or the mean tile when it was
    // not measured) displaced by its offset, under the partition-of-unity window of the cell kernel
    // (centred at (n, m) + centre + offset). Without offsets and variants the windows sum to 1 and this
    // is periodic_part; with them the windows are renormalised where they overlap unevenly.
    std::map<std::pair<int, int>, size_t> measured;
    for (size_t c = 0; c < lm.cell_index.size(); ++c) measured[{lm.cell_index[c].x, lm.cell_index[c].y}] = c;
    Plane p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec2 g = lm.Linv * (glm::dvec2(x + 0.5, y + 0.5) - lm.origin) - lm.centre;
            const int n0 = static_cast<int>(std::floor(g.x)), m0 = static_cast<int>(std::floor(g.y));
            double sw = 0.0, sv = 0.0;
            for (int m = m0 - 1; m <= m0 + 2; ++m)
                for (int n = n0 - 1; n <= n0 + 2; ++n) {
                    glm::dvec2 off(0.0);
                    double phi = 0.0;
                    const Plane* t = &mean;
                    const auto it = measured.find({n, m});
                    if (it != measured.end()) {
                        off = lm.cell_offset[it->second];
                        if (it->second < lm.cell_rotation.size()) phi = lm.cell_rotation[it->second];
                        if (lm.variants >= 2) t = &tiles[size_t(lm.cell_variant[it->second])];
                    }
                    const double wgt = pou(g.x - n - off.x) * pou(g.y - m - off.y);
                    if (wgt == 0.0) continue;
                    sw += wgt;
                    // The tile point this pixel shows: the cell's rotation undone about the element's centroid.
                    const glm::dvec2 o = lm.rotation_centre;
                    const glm::dvec2 d(g.x + lm.centre.x - n - off.x - o.x, g.y + lm.centre.y - m - off.y - o.y);
                    const double c = std::cos(phi), sn = std::sin(phi);
                    sv += wgt * tile_at(*t, o.x + c * d.x + sn * d.y, o.y - sn * d.x + c * d.y);
                }
            p(x, y) = static_cast<float>(sw > 0.0 ? sv / sw : 0.0);
        }
    return p;
}

Plane periodic_part(const Plane& tile, const LatticeModel& lm, int w, int h) {
    Plane p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec2 g = lm.Linv * (glm::dvec2(x + 0.5, y + 0.5) - lm.origin);
            p(x, y) = static_cast<float>(tile_at(tile, g.x - std::floor(g.x), g.y - std::floor(g.y)));
        }
    return p;
}

CellTarget cell_target(const Plane& tile, const LatticeModel& lm, int pitch) {
    const glm::dvec2 a = lm.L[0], b = lm.L[1];
    const double hx = std::fabs(a.x) + std::fabs(b.x), hy = std::fabs(a.y) + std::fabs(b.y);
    CellTarget ct;
    FitWindow& w = ct.window;
    w.pitch = pitch;
    w.width = static_cast<int>(std::ceil(2.0 * hx / pitch));
    w.height = static_cast<int>(std::ceil(2.0 * hy / pitch));
    w.x0 = -0.5 * w.width * pitch;
    w.y0 = -0.5 * w.height * pitch;
    ct.t.assign(size_t(w.width) * w.height, 0.f);
    for (int j = 0; j < w.height; ++j)
        for (int i = 0; i < w.width; ++i) {
            const glm::dvec2 x(w.x0 + pitch * i + 0.5, w.y0 + pitch * j + 0.5);
            const glm::dvec2 g = lm.Linv * x;
            const double win = pou(g.x) * pou(g.y);
            if (win == 0.0) continue;
            ct.t[size_t(j) * w.width + i] = static_cast<float>(win * tile_at(tile, lm.centre.x + g.x, lm.centre.y + g.y));
        }
    w.target = ct.t.data();
    w.sigma_min = std::max(0.5, 0.5 * pitch);
    // At most half a cell in every direction of the lattice frame: half the smallest singular value of L
    // (pixels). The lengths of a and b would allow a Gaussian several cells wide across an elongated or
    // sheared cell, past the model's support limit (limits::kMaxSupport, 8 cells): wood2's spurious lattice of
    // (7.3, 1.0) and (-7.5, 40.5) px gave a variant kernel of support 11.5 cells, and the fit threw.
    const double tr = glm::dot(a, a) + glm::dot(b, b), dt = a.x * b.y - a.y * b.x;
    const double smin = std::sqrt(std::max(0.0, 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * dt * dt)))));
    w.sigma_max = std::max(0.5 * smin, w.sigma_min);
    return ct;
}

PixelGaussian to_cell_frame(const PixelGaussian& g, const LatticeModel& lm) {
    // x = L u: m = (x - c)^T P (x - c) = (u - L^-1 c)^T L^T P L (u - L^-1 c).
    const glm::dmat2 P(g.pxx, g.pxy, g.pxy, g.pyy);
    const glm::dmat2 Pg = glm::transpose(lm.L) * P * lm.L;
    const glm::dvec2 c = lm.Linv * glm::dvec2(g.cx, g.cy);
    PixelGaussian o;
    o.amplitude = g.amplitude;
    o.cx = c.x;
    o.cy = c.y;
    o.pxx = Pg[0][0];
    o.pxy = 0.5 * (Pg[0][1] + Pg[1][0]);
    o.pyy = Pg[1][1];
    return o;
}

}  // namespace lcsn::fit::detail
