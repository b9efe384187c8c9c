// By-example fitting: J Gaussians per block, by ellipse fitting (the paper's method) or by greedy
// initialisation + Levenberg-Marquardt (see gaussians.hpp).
#include "lcsn/fit/gaussians.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lcsn::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The asset's tapered profile (docs/model.md, "Truncation"): G(m) = (exp(-m/2) - alpha + beta m) / (1 - alpha)
// for m < m_max, 0 beyond, so a fitted Gaussian is drawn exactly as the renderer draws it.
struct Profile {
    double m_max, alpha, beta, h0inv;
    Profile() {
        m_max = 2.0 * std::log(1.0 / kFitCutoff);
        alpha = kFitCutoff * (1.0 + m_max / 2.0);
        beta = kFitCutoff / 2.0;
        h0inv = 1.0 / (1.0 - alpha);
    }
    double value(double m) const { return (std::exp(-0.5 * m) - alpha + beta * m) * h0inv; }
    // value and derivative d G / d m
    void eval(double m, double& g, double& dg) const {
        const double e = std::exp(-0.5 * m);
        g = (e - alpha + beta * m) * h0inv;
        dg = (beta - 0.5 * e) * h0inv;
    }
};
const Profile& profile() {
    static const Profile p;
    return p;
}

// LM parameters of one Gaussian: amplitude, centre, Cholesky factor L of P = L L^T (log diagonal).
struct Params {
    double a, cx, cy, lp, q, ls;   // l11 = exp(lp), l21 = q, l22 = exp(ls)
};

Params to_params(const PixelGaussian& g) {
    const double l11 = std::sqrt(std::max(g.pxx, 1e-300));
    const double l21 = g.pxy / l11;
    const double l22 = std::sqrt(std::max(g.pyy - l21 * l21, 1e-300));
    return {g.amplitude, g.cx, g.cy, std::log(l11), l21, std::log(l22)};
}

PixelGaussian to_gaussian(const Params& p) {
    const double l11 = std::exp(p.lp), l21 = p.q, l22 = std::exp(p.ls);
    PixelGaussian g;
    g.amplitude = p.a;
    g.cx = p.cx;
    g.cy = p.cy;
    g.pxx = l11 * l11;
    g.pxy = l11 * l21;
    g.pyy = l21 * l21 + l22 * l22;
    return g;
}

// Clamps the eigenvalues of P to [1 / smax^2, 1 / smin^2].
void clamp_shape(PixelGaussian& g, double smin, double smax) {
    const double a = g.pxx, b = g.pxy, c = g.pyy;
    const double mid = 0.5 * (a + c), rad = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    double l1 = mid + rad, l2 = mid - rad;  // l1 >= l2
    const double lo = 1.0 / (smax * smax), hi = 1.0 / (smin * smin);
    const double c1 = std::clamp(l1, lo, hi), c2 = std::clamp(l2, lo, hi);
    if (c1 == l1 && c2 == l2 && std::isfinite(l1) && std::isfinite(l2)) return;
    const double t = 0.5 * std::atan2(2.0 * b, a - c);  // eigenvector of l1
    const double co = std::cos(t), si = std::sin(t);
    g.pxx = c1 * co * co + c2 * si * si;
    g.pxy = (c1 - c2) * co * si;
    g.pyy = c1 * si * si + c2 * co * co;
}

// Pixel box of a Gaussian's cut-off ellipse inside a window (empty when i0 > i1 or j0 > j1).
struct Box {
    int i0, i1, j0, j1;
};
Box box_of(const PixelGaussian& g, const FitWindow& w) {
    const double det = g.pxx * g.pyy - g.pxy * g.pxy;
    const double r = cut_radius();
    const double hx = r * std::sqrt(std::max(g.pyy / det, 0.0)), hy = r * std::sqrt(std::max(g.pxx / det, 0.0));
    // sample i has its centre at x0 + pitch i + 0.5
    const double ip = 1.0 / w.pitch;
    const double fx0 = (g.cx - hx - w.x0 - 0.5) * ip, fx1 = (g.cx + hx - w.x0 - 0.5) * ip;
    const double fy0 = (g.cy - hy - w.y0 - 0.5) * ip, fy1 = (g.cy + hy - w.y0 - 0.5) * ip;
    Box b;
    b.i0 = static_cast<int>(std::max(0.0, std::ceil(fx0)));
    b.i1 = static_cast<int>(std::min(double(w.width - 1), std::floor(fx1)));
    b.j0 = static_cast<int>(std::max(0.0, std::ceil(fy0)));
    b.j1 = static_cast<int>(std::min(double(w.height - 1), std::floor(fy1)));
    if (!(std::isfinite(fx0) && std::isfinite(fx1) && std::isfinite(fy0) && std::isfinite(fy1))) b = {0, -1, 0, -1};
    return b;
}

// Sum of squared residuals of the model (sum of `gs`) against `target` over the window, and optionally
// J^T J (upper triangle filled, then mirrored) and J^T r, accumulated only inside each Gaussian's box.
class Evaluator {
public:
    Evaluator(const FitWindow& w, const double* target) : w_(w), t_(target) {
        t2_ = 0.0;
        for (int i = 0; i < w.width * w.height; ++i) t2_ += t_[i] * t_[i];
    }

    double sse(const std::vector<Params>& ps, std::vector<double>* jtj, std::vector<double>* jtr) {
        const int n = static_cast<int>(ps.size());
        const int np = 6 * n;
        const Profile& pr = profile();
        gs_.resize(n);
        boxes_.resize(n);
        pre_.resize(n);
        for (int k = 0; k < n; ++k) {
            gs_[k] = to_gaussian(ps[k]);
            boxes_[k] = box_of(gs_[k], w_);
            pre_[k] = {std::exp(ps[k].lp), ps[k].q, std::exp(ps[k].ls), 0.0, 0.0, 0.0};
        }
        if (jtj) {
            jtj->assign(size_t(np) * np, 0.0);
            jtr->assign(np, 0.0);
        }
        double sse = t2_;
        std::vector<int> row;
        row.reserve(n);
        struct Act {
            int k;
            double d[6];
        };
        std::vector<Act> act(n);
        for (int j = 0; j < w_.height; ++j) {
            row.clear();
            int lo = w_.width, hi = -1;
            for (int k = 0; k < n; ++k)
                if (j >= boxes_[k].j0 && j <= boxes_[k].j1 && boxes_[k].i0 <= boxes_[k].i1) {
                    row.push_back(k);
                    lo = std::min(lo, boxes_[k].i0);
                    hi = std::max(hi, boxes_[k].i1);
                }
            if (row.empty()) continue;
            const double y = w_.y0 + w_.pitch * j + 0.5;
            for (int k : row) {  // per-row terms: ey, l21 ey, u2 = l22 ey
                Pre& q = pre_[k];
                q.ey = y - ps[k].cy;
                q.t = q.l21 * q.ey;
                q.u2 = q.l22 * q.ey;
            }
            const double* trow = t_ + size_t(j) * w_.width;
            for (int i = lo; i <= hi; ++i) {
                const double x = w_.x0 + w_.pitch * i + 0.5;
                double model = 0.0;
                int na = 0;
                for (int k : row) {
                    const Box& b = boxes_[k];
                    if (i < b.i0 || i > b.i1) continue;
                    const Params& p = ps[k];
                    const Pre& q = pre_[k];
                    const double l11 = q.l11, l21 = q.l21, l22 = q.l22;
                    const double ex = x - p.cx, ey = q.ey;
                    const double u1 = l11 * ex + q.t, u2 = q.u2;
                    const double m = u1 * u1 + u2 * u2;
                    if (m >= pr.m_max) continue;
                    double g, dg;
                    pr.eval(m, g, dg);
                    model += p.a * g;
                    if (jtj) {
                        Act& a = act[na++];
                        a.k = k;
                        const double s = p.a * dg;  // d value / d m
                        a.d[0] = g;
                        a.d[1] = s * (-2.0 * u1 * l11);
                        a.d[2] = s * (-2.0 * (u1 * l21 + u2 * l22));
                        a.d[3] = s * (2.0 * u1 * ex * l11);
                        a.d[4] = s * (2.0 * u1 * ey);
                        a.d[5] = s * (2.0 * u2 * u2);
                    }
                }
                const double t = trow[i];
                const double r = model - t;
                sse += r * r - t * t;
                if (jtj && na > 0) {
                    double* JTJ = jtj->data();
                    double* JTr = jtr->data();
                    for (int a = 0; a < na; ++a) {
                        const Act& A = act[a];
                        const int ra = 6 * A.k;
                        for (int p = 0; p < 6; ++p) JTr[ra + p] += A.d[p] * r;
                        for (int p = 0; p < 6; ++p) {
                            double* jrow = JTJ + size_t(ra + p) * np;
                            const double dp = A.d[p];
                            for (int q = p; q < 6; ++q) jrow[ra + q] += dp * A.d[q];
                            for (int b = a + 1; b < na; ++b) {
                                const Act& B = act[b];
                                const int rb = 6 * B.k;
                                for (int q = 0; q < 6; ++q) jrow[rb + q] += dp * B.d[q];
                            }
                        }
                    }
                }
            }
        }
        if (jtj) {
            double* JTJ = jtj->data();
            for (int r = 0; r < np; ++r)
                for (int c = r + 1; c < np; ++c) JTJ[size_t(c) * np + r] = JTJ[size_t(r) * np + c];
        }
        return std::max(sse, 0.0);
    }

private:
    const FitWindow& w_;
    const double* t_;
    double t2_;
    std::vector<PixelGaussian> gs_;
    std::vector<Box> boxes_;
    struct Pre {
        double l11, l21, l22, ey, t, u2;
    };
    std::vector<Pre> pre_;
};

void project(Params& p, const FitWindow& w) {
    if (!std::isfinite(p.a)) p.a = 0.0;
    const double ex = w.pitch * w.width, ey = w.pitch * w.height;
    p.cx = std::clamp(std::isfinite(p.cx) ? p.cx : w.x0 + 0.5 * ex, w.x0, w.x0 + ex);
    p.cy = std::clamp(std::isfinite(p.cy) ? p.cy : w.y0 + 0.5 * ey, w.y0, w.y0 + ey);
    if (!std::isfinite(p.lp)) p.lp = 0.0;
    if (!std::isfinite(p.ls)) p.ls = 0.0;
    if (!std::isfinite(p.q)) p.q = 0.0;
    p.lp = std::clamp(p.lp, -30.0, 30.0);
    p.ls = std::clamp(p.ls, -30.0, 30.0);
    PixelGaussian g = to_gaussian(p);
    clamp_shape(g, w.sigma_min, w.sigma_max);
    const Params c = to_params(g);
    p.lp = c.lp;
    p.q = c.q;
    p.ls = c.ls;
}

// Levenberg-Marquardt on `ps` against `target`; returns the number of iterations.
int levenberg_marquardt(const FitWindow& w, const double* target, std::vector<Params>& ps, int iterations,
                        double* initial, double* final_sse) {
    Evaluator ev(w, target);
    const int np = 6 * static_cast<int>(ps.size());
    std::vector<double> jtj, jtr, tjtj, tjtr;
    double cost = ev.sse(ps, &jtj, &jtr);
    if (initial) *initial = cost;
    double lambda = 1e-3;
    int it = 0;
    cv::Mat A(np, np, CV_64F), b(np, 1, CV_64F), delta;
    std::vector<Params> trial;
    for (; it < iterations; ++it) {
        if (cost <= 0.0) break;
        double dmax = 0.0;
        for (int r = 0; r < np; ++r) dmax = std::max(dmax, jtj[size_t(r) * np + r]);
        if (dmax <= 0.0) break;
        for (int r = 0; r < np; ++r) {
            double* arow = A.ptr<double>(r);
            for (int c = 0; c < np; ++c) arow[c] = jtj[size_t(r) * np + c];
            arow[r] += lambda * jtj[size_t(r) * np + r] + 1e-9 * dmax;
            b.at<double>(r) = -jtr[r];
        }
        if (!cv::solve(A, b, delta, cv::DECOMP_CHOLESKY)) {
            lambda *= 10.0;
            if (lambda > 1e10) break;
            continue;
        }
        trial = ps;
        for (size_t k = 0; k < ps.size(); ++k) {
            const double* d = delta.ptr<double>() + 6 * k;
            Params& p = trial[k];
            p.a += d[0];
            p.cx += d[1];
            p.cy += d[2];
            // Bound the shape step: the log-diagonal at most ~x2 per iteration.
            p.lp += std::clamp(d[3], -0.7, 0.7);
            p.q += d[4];
            p.ls += std::clamp(d[5], -0.7, 0.7);
            project(p, w);
        }
        const double c = ev.sse(trial, &tjtj, &tjtr);
        if (c < cost) {
            const double rel = (cost - c) / cost;
            ps.swap(trial);
            jtj.swap(tjtj);
            jtr.swap(tjtr);
            cost = c;
            lambda = std::max(lambda * 0.3, 1e-9);
            if (rel < 1e-7) {
                ++it;
                break;
            }
        } else {
            lambda *= 5.0;
            if (lambda > 1e10) break;
        }
    }
    if (final_sse) *final_sse = cost;
    return it;
}

// Second moments of the region connected to (pi, pj) where sign * s > level, weights sign * r.
bool region_moments(const std::vector<double>& s, const std::vector<double>& r, int W, int H, int pi, int pj,
                    double sign, double level, double& mx, double& my, double& cxx, double& cxy, double& cyy,
                    std::vector<uint8_t>& seen) {
    std::fill(seen.begin(), seen.end(), 0);
    std::vector<int> stack{pj * W + pi};
    seen[size_t(pj) * W + pi] = 1;
    double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    while (!stack.empty()) {
        const int idx = stack.back();
        stack.pop_back();
        const int x = idx % W, y = idx / W;
        const double wgt = std::max(sign * r[size_t(idx)], 0.0);
        sw += wgt;
        sx += wgt * x;
        sy += wgt * y;
        sxx += wgt * x * x;
        sxy += wgt * x * y;
        syy += wgt * y * y;
        const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto& n : nb) {
            if (n[0] < 0 || n[1] < 0 || n[0] >= W || n[1] >= H) continue;
            const size_t ni = size_t(n[1]) * W + n[0];
            if (seen[ni] || sign * s[ni] <= level) continue;
            seen[ni] = 1;
            stack.push_back(int(ni));
        }
    }
    if (sw <= 0.0) return false;
    mx = sx / sw;
    my = sy / sw;
    cxx = sxx / sw - mx * mx;
    cxy = sxy / sw - mx * my;
    cyy = syy / sw - my * my;
    return true;
}

std::vector<PixelGaussian> fit_lm(const FitWindow& w, int J, FitStats* stats) {
    const int W = w.width, H = w.height;
    const size_t n = size_t(W) * H;
    std::vector<double> target(w.target, w.target + n);
    std::vector<double> res = target;
    std::vector<double> smooth(n);
    std::vector<uint8_t> seen(n);
    std::vector<Params> ps;
    double tmax = 0.0;
    for (double t : target) tmax = std::max(tmax, std::fabs(t));
    if (tmax <= 0.0) return {};
    const Profile& pr = profile();
    for (int j = 0; j < J; ++j) {
        cv::Mat rm(H, W, CV_64F, res.data()), sm(H, W, CV_64F, smooth.data());
        cv::GaussianBlur(rm, sm, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_CONSTANT);
        size_t best = 0;
        for (size_t i = 1; i < n; ++i)
            if (std::fabs(smooth[i]) > std::fabs(smooth[best])) best = i;
        const double peak = smooth[best];
        if (std::fabs(peak) <= 1e-6 * tmax) break;
        const double sign = peak > 0.0 ? 1.0 : -1.0;
        const int pi = int(best % W), pj = int(best / W);
        double mx = pi, my = pj, cxx = 1.0, cxy = 0.0, cyy = 1.0;
        if (region_moments(smooth, res, W, H, pi, pj, sign, 0.25 * std::fabs(peak), mx, my, cxx, cxy, cyy, seen)) {
            // Moments of a Gaussian cut at a quarter of its peak (m <= 2 ln 4) are 0.538 of its covariance.
            const double f = 1.858;
            const double p2 = double(w.pitch) * w.pitch;
            cxx = (cxx * f + 1.0 / 12.0) * p2;
            cyy = (cyy * f + 1.0 / 12.0) * p2;
            cxy *= f * p2;
        }
        const double det = cxx * cyy - cxy * cxy;
        PixelGaussian g;
        g.amplitude = peak;
        g.cx = w.x0 + w.pitch * mx + 0.5;
        g.cy = w.y0 + w.pitch * my + 0.5;
        if (det > 1e-12) {
            g.pxx = cyy / det;
            g.pxy = -cxy / det;
            g.pyy = cxx / det;
        }
        clamp_shape(g, w.sigma_min, w.sigma_max);
        std::vector<Params> one{to_params(g)};
        project(one[0], w);
        levenberg_marquardt(w, res.data(), one, 8, nullptr, nullptr);
        // A region of thin connected lines (a mortar network) gives moments far wider than any one line:
        // such a Gaussian fits worse than none and the refinement drives its amplitude to zero, leaving
        // the residual, and so the next peak, unchanged. Start again from a small round Gaussian there.
        if (!(std::fabs(to_gaussian(one[0]).amplitude) > 0.01 * std::fabs(peak))) {
            PixelGaussian s0 = from_sigma(peak, w.x0 + w.pitch * pi + 0.5, w.y0 + w.pitch * pj + 0.5,
                                          std::max(w.sigma_min, 1.0), std::max(w.sigma_min, 1.0), 0.0);
            clamp_shape(s0, w.sigma_min, w.sigma_max);
            one[0] = to_params(s0);
            project(one[0], w);
            levenberg_marquardt(w, res.data(), one, 8, nullptr, nullptr);
        }
        ps.push_back(one[0]);
        // Subtract it from the residual.
        const PixelGaussian fg = to_gaussian(one[0]);
        const Box b = box_of(fg, w);
        for (int y = b.j0; y <= b.j1; ++y)
            for (int x = b.i0; x <= b.i1; ++x) {
                const double ex = w.x0 + w.pitch * x + 0.5 - fg.cx, ey = w.y0 + w.pitch * y + 0.5 - fg.cy;
                const double m = fg.pxx * ex * ex + 2.0 * fg.pxy * ex * ey + fg.pyy * ey * ey;
                if (m < pr.m_max) res[size_t(y) * W + x] -= fg.amplitude * pr.value(m);
            }
    }
    FitStats st;
    st.iterations = levenberg_marquardt(w, target.data(), ps, kLmIterations, &st.initial_sse, &st.final_sse);
    if (stats) *stats = st;
    std::vector<PixelGaussian> out;
    for (const Params& p : ps) out.push_back(to_gaussian(p));
    return out;
}

// ---- Ellipse fitting (the paper's method) ----
std::vector<PixelGaussian> fit_ellipse(const FitWindow& w, int J) {
    const int W = w.width, H = w.height;
    const double k_half = std::sqrt(2.0 * std::log(2.0));  // half-peak contour at 1.1774 sigma
    struct Cand {
        PixelGaussian g;
        double score;
    };
    std::vector<Cand> cands;
    for (double sign : {1.0, -1.0}) {
        double peak = 0.0;
        for (int i = 0; i < W * H; ++i) peak = std::max(peak, sign * double(w.target[i]));
        if (peak <= 0.0) continue;
        cv::Mat bin(H, W, CV_8U);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                bin.at<uint8_t>(y, x) = sign * double(w.target[size_t(y) * W + x]) > 0.5 * peak ? 255 : 0;
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        for (const auto& c : contours) {
            double cx, cy, s1, s2, rot;
            const double area = std::max(cv::contourArea(c), 1.0);
            bool ok = false;
            if (c.size() >= 5) {
                const cv::RotatedRect e = cv::fitEllipse(c);
                if (std::isfinite(e.center.x) && std::isfinite(e.center.y) && std::isfinite(e.size.width) &&
                    std::isfinite(e.size.height) && e.size.width > 0 && e.size.height > 0 &&
                    e.size.width < 4.0 * (W + H) && e.size.height < 4.0 * (W + H)) {
                    cx = e.center.x;
                    cy = e.center.y;
                    s1 = 0.5 * e.size.width / k_half;
                    s2 = 0.5 * e.size.height / k_half;
                    rot = e.angle * kPi / 180.0;
                    ok = true;
                }
            }
            if (!ok) {
                const cv::Rect r = cv::boundingRect(c);
                cx = r.x + 0.5 * (r.width - 1);
                cy = r.y + 0.5 * (r.height - 1);
                s1 = s2 = std::sqrt(area / kPi) / k_half;
                rot = 0.0;
            }
            double amp = 0.0;  // the peak inside the contour's bounding box
            const cv::Rect r = cv::boundingRect(c);
            for (int y = r.y; y < r.y + r.height; ++y)
                for (int x = r.x; x < r.x + r.width; ++x)
                    if (bin.at<uint8_t>(y, x)) amp = std::max(amp, sign * double(w.target[size_t(y) * W + x]));
            s1 *= w.pitch;
            s2 *= w.pitch;
            s1 = std::clamp(s1, w.sigma_min, w.sigma_max);
            s2 = std::clamp(s2, w.sigma_min, w.sigma_max);
            const double px = std::clamp(w.x0 + w.pitch * cx + 0.5, w.x0, w.x0 + double(w.pitch) * W);
            const double py = std::clamp(w.y0 + w.pitch * cy + 0.5, w.y0, w.y0 + double(w.pitch) * H);
            cands.push_back({from_sigma(sign * amp, px, py, s1, s2, rot), amp * area});
        }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.score > b.score; });
    if (static_cast<int>(cands.size()) > J) cands.resize(J);
    std::vector<PixelGaussian> out;
    for (const Cand& c : cands) out.push_back(c.g);
    solve_amplitudes(w, out);
    return out;
}

}  // namespace

const char* method_name(Method m) { return m == Method::Lm ? "lm" : "ellipse"; }

double cut_radius() { return std::sqrt(profile().m_max); }

std::vector<PixelGaussian> fit_gaussians(const FitWindow& w, int J, Method method, FitStats* stats) {
    if (w.width <= 0 || w.height <= 0 || !w.target || J < 1) return {};
    if (method == Method::Ellipse) {
        std::vector<PixelGaussian> g = fit_ellipse(w, J);
        if (stats) {
            *stats = FitStats{};
        }
        return g;
    }
    return fit_lm(w, J, stats);
}

void refine_lm(const FitWindow& w, std::vector<PixelGaussian>& g, int iterations, FitStats* stats) {
    if (g.empty()) return;
    std::vector<double> target(w.target, w.target + size_t(w.width) * w.height);
    std::vector<Params> ps;
    for (const PixelGaussian& x : g) {
        PixelGaussian c = x;
        clamp_shape(c, w.sigma_min, w.sigma_max);
        ps.push_back(to_params(c));
        project(ps.back(), w);
    }
    FitStats st;
    st.iterations = levenberg_marquardt(w, target.data(), ps, iterations, &st.initial_sse, &st.final_sse);
    if (stats) *stats = st;
    for (size_t k = 0; k < g.size(); ++k) g[k] = to_gaussian(ps[k]);
}

void solve_amplitudes(const FitWindow& w, std::vector<PixelGaussian>& g) {
    const int n = static_cast<int>(g.size());
    if (n == 0) return;
    const Profile& pr = profile();
    cv::Mat M = cv::Mat::zeros(n, n, CV_64F), b = cv::Mat::zeros(n, 1, CV_64F);
    std::vector<Box> boxes(n);
    for (int k = 0; k < n; ++k) boxes[k] = box_of(g[k], w);
    std::vector<double> val(n);
    std::vector<int> act;
    for (int j = 0; j < w.height; ++j) {
        const double y = w.y0 + w.pitch * j + 0.5;
        for (int i = 0; i < w.width; ++i) {
            const double x = w.x0 + w.pitch * i + 0.5;
            act.clear();
            for (int k = 0; k < n; ++k) {
                const Box& bx = boxes[k];
                if (i < bx.i0 || i > bx.i1 || j < bx.j0 || j > bx.j1) continue;
                const double ex = x - g[k].cx, ey = y - g[k].cy;
                const double m = g[k].pxx * ex * ex + 2.0 * g[k].pxy * ex * ey + g[k].pyy * ey * ey;
                if (m >= pr.m_max) continue;
                val[k] = pr.value(m);
                act.push_back(k);
            }
            const double t = w.target[size_t(j) * w.width + i];
            for (size_t a = 0; a < act.size(); ++a) {
                const int ka = act[a];
                b.at<double>(ka) += val[ka] * t;
                for (size_t c = a; c < act.size(); ++c) M.at<double>(ka, act[c]) += val[ka] * val[act[c]];
            }
        }
    }
    double tr = 0.0;
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < r; ++c) M.at<double>(r, c) = M.at<double>(c, r);
        tr += M.at<double>(r, r);
    }
    if (tr <= 0.0) {
        for (PixelGaussian& x : g) x.amplitude = 0.0;
        return;
    }
    for (int r = 0; r < n; ++r) M.at<double>(r, r) += 1e-9 * tr / n;
    cv::Mat a;
    if (!cv::solve(M, b, a, cv::DECOMP_CHOLESKY)) cv::solve(M, b, a, cv::DECOMP_SVD);
    for (int k = 0; k < n; ++k) g[k].amplitude = std::isfinite(a.at<double>(k)) ? a.at<double>(k) : 0.0;
}

void draw_gaussians(const std::vector<PixelGaussian>& gs, Plane& plane, bool periodic) {
    const Profile& pr = profile();
    const double r = cut_radius();
    const int W = plane.width, H = plane.height;
    for (const PixelGaussian& g : gs) {
        if (g.amplitude == 0.0) continue;
        const double det = g.pxx * g.pyy - g.pxy * g.pxy;
        if (!(det > 0.0)) continue;
        const double hx = r * std::sqrt(g.pyy / det), hy = r * std::sqrt(g.pxx / det);
        int i0 = int(std::ceil(g.cx - hx - 0.5)), i1 = int(std::floor(g.cx + hx - 0.5));
        int j0 = int(std::ceil(g.cy - hy - 0.5)), j1 = int(std::floor(g.cy + hy - 0.5));
        if (!periodic) {
            i0 = std::max(i0, 0);
            j0 = std::max(j0, 0);
            i1 = std::min(i1, W - 1);
            j1 = std::min(j1, H - 1);
        }
        for (int j = j0; j <= j1; ++j) {
            const double ey = j + 0.5 - g.cy;
            const int yy = ((j % H) + H) % H;
            for (int i = i0; i <= i1; ++i) {
                const double ex = i + 0.5 - g.cx;
                const double m = g.pxx * ex * ex + 2.0 * g.pxy * ex * ey + g.pyy * ey * ey;
                if (m >= pr.m_max) continue;
                const int xx = ((i % W) + W) % W;
                plane(xx, yy) += static_cast<float>(g.amplitude * pr.value(m));
            }
        }
    }
}

void sigma_rotation(const PixelGaussian& g, double& s1, double& s2, double& rotation) {
    const double det = g.pxx * g.pyy - g.pxy * g.pxy;
    // Sigma = P^-1 = [pyy, -pxy; -pxy, pxx] / det
    const double a = g.pyy / det, b = -g.pxy / det, c = g.pxx / det;
    const double mid = 0.5 * (a + c), rad = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    s1 = std::sqrt(std::max(mid + rad, 0.0));
    s2 = std::sqrt(std::max(mid - rad, 0.0));
    rotation = 0.5 * std::atan2(2.0 * b, a - c);
}

PixelGaussian from_sigma(double amplitude, double cx, double cy, double s1, double s2, double rotation) {
    const double a = 1.0 / (s1 * s1), b = 1.0 / (s2 * s2);
    const double co = std::cos(rotation), si = std::sin(rotation);
    PixelGaussian g;
    g.amplitude = amplitude;
    g.cx = cx;
    g.cy = cy;
    g.pxx = a * co * co + b * si * si;
    g.pxy = (a - b) * co * si;
    g.pyy = a * si * si + b * co * co;
    return g;
}

Gaussian to_model(const PixelGaussian& g, double ox, double oy, double cell_px) {
    double s1, s2, rot;
    sigma_rotation(g, s1, s2, rot);
    Gaussian m;
    m.amplitude = g.amplitude;
    m.center = glm::dvec2((g.cx - ox) / cell_px, (g.cy - oy) / cell_px);
    m.sigma = glm::dvec2(s1 / cell_px, s2 / cell_px);
    m.rotation = rot;
    return m;
}

}  // namespace lcsn::fit
