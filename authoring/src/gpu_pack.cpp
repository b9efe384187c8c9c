// Packs a CompiledTexture into the vec4 array the shader library reads (see gpu_pack.hpp and
// docs/shaderlib.md, "Data layout").
#include "lcsn/gpu_pack.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <variant>

namespace lcsn {
namespace {

namespace L = gpu_layout;

constexpr int kMaxIndex = 1 << 24;  // integers stored as float values must stay below 2^24

[[noreturn]] void fail(const std::string& where, const std::string& what) {
    throw std::invalid_argument("pack_gpu: " + where + ": " + what);
}

std::string layer_name(size_t i) { return "layers[" + std::to_string(i) + "]"; }

class Packer {
public:
    explicit Packer(const CompiledTexture& tex) : tex_(tex) {}

    GpuData run() {
        const size_t n = tex_.layers.size();
        if (n == 0 || n > static_cast<size_t>(limits::kMaxLayers))
            fail("layers", std::to_string(n) + " layers, expected 1.." + std::to_string(limits::kMaxLayers));
        out_.data.assign(L::kHeaderSize, glm::vec4(0.f));
        check_references();
        std::vector<int> offsets;
        for (size_t i = 0; i < n; ++i) {
            offsets.push_back(size());
            if (const auto* sp = std::get_if<CSpot>(&tex_.layers[i].body)) pack_spot(i, *sp);
            else pack_lrp(i, std::get<CLrp>(tex_.layers[i].body));
        }
        if (size() >= kMaxIndex) fail("texture", std::to_string(size()) + " vec4, more than 2^24");
        // Header.
        auto& d = out_.data;
        d[L::kHeaderInfo] = glm::vec4(static_cast<float>(L::kVersion), static_cast<float>(n),
                                      static_cast<float>(size()), static_cast<float>(out_.features));
        const bool summed_any = !tex_.output_layers.empty();
        if (!summed_any) fail("texture", "no output layer with a weight > 0");
        d[L::kHeaderOutput] = glm::vec4(static_cast<float>(tex_.output.mid),
                                        output_scale(tex_),
                                        tex_.output.clamp ? 1.f : 0.f, static_cast<float>(tex_.output_layers.size()));
        d[L::kHeaderTile] = glm::vec4(static_cast<float>(tex_.tile_period.x), static_cast<float>(tex_.tile_period.y), 0.f, 0.f);
        d[L::kHeaderNeeds] = glm::vec4(static_cast<float>(out_.max_impulses), static_cast<float>(out_.max_gaussians),
                                       static_cast<float>(out_.max_cell_span), static_cast<float>(out_.max_shapes));
        d[L::kHeaderNeeds2] = glm::vec4(static_cast<float>(out_.max_cosines), static_cast<float>(out_.max_strata),
                                        static_cast<float>(max_freqs_), static_cast<float>(max_table_));
        for (size_t i = 0; i < n; ++i) d[L::kHeaderLayers + i / 4][static_cast<int>(i % 4)] = static_cast<float>(offsets[i]);
        out_.width = L::kTexelsPerRow;
        out_.height = (size() + out_.width - 1) / out_.width;
        return out_;
    }

private:
    int size() const { return static_cast<int>(out_.data.size()); }
    int push(glm::vec4 v) {
        out_.data.push_back(v);
        return size() - 1;
    }
    static float f(int v) { return static_cast<float>(v); }
    static float hi16(uint32_t w) { return static_cast<float>(w >> 16u); }
    static float lo16(uint32_t w) { return static_cast<float>(w & 0xffffu); }
    static void check_int(const std::string& where, long long v, long long lo, long long hi) {
        if (v < lo || v > hi)
            fail(where, std::to_string(v) + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    }

    bool is_density_layer(int index) const {
        return index >= 0 && index < static_cast<int>(tex_.layers.size()) &&
               tex_.layers[static_cast<size_t>(index)].role == LayerRole::Density;
    }
    static bool references_layer(const CSpot& sp) {
        return sp.density.type == CDensity::Layer || sp.select_density.type == CDensity::Layer || sp.rotation.layer >= 0 ||
               sp.scale.layer >= 0;
    }

    // Layer references: only to density-role layers, and a density-role layer references none
    // (the shader evaluates density layers with a separate, non-recursive function).
    void check_references() {
        for (size_t i = 0; i < tex_.layers.size(); ++i) {
            const CLayer& l = tex_.layers[i];
            const auto* sp = std::get_if<CSpot>(&l.body);
            if (!sp) continue;
            const auto check = [&](int ref, const std::string& field) {
                if (ref < 0) return;
                if (!is_density_layer(ref))
                    fail(layer_name(i) + "." + field, "layer " + std::to_string(ref) + " is not a density-role layer");
                if (l.role == LayerRole::Density)
                    fail(layer_name(i) + "." + field, "a density-role layer cannot itself depend on a layer");
                out_.features |= L::kFeatureDensityLayers;
            };
            for (const CDensity* d : {&sp->density, &sp->select_density})
                if (d->type == CDensity::Profile || d->type == CDensity::Image) out_.features |= L::kFeatureDensityMaps;
            if (sp->density.type == CDensity::Layer) check(sp->density.layer, "density.layer");
            if (sp->select_density.type == CDensity::Layer) check(sp->select_density.layer, "kernel_select.density.layer");
            check(sp->rotation.layer, "rotation.layer");
            check(sp->scale.layer, "scale.layer");
        }
    }

    void common(size_t i, const CLayer& l, int type, int slot3, double mean, double stddev, float support) {
        const bool summed = std::find(tex_.output_layers.begin(), tex_.output_layers.end(), static_cast<int>(i)) !=
                            tex_.output_layers.end();
        const uint32_t seed = std::holds_alternative<CSpot>(l.body) ? std::get<CSpot>(l.body).seed : std::get<CLrp>(l.body).seed;
        push(glm::vec4(f(type), l.role == LayerRole::Density ? 1.f : 0.f, summed ? 1.f : 0.f, f(slot3)));
        push(glm::vec4(hi16(seed), lo16(seed), static_cast<float>(mean), static_cast<float>(stddev)));
        // The Eq. 4 factor exactly as the reference computes it: float(weight / stddev).
        push(glm::vec4(summed ? static_cast<float>(l.weight / stddev) : 0.f, static_cast<float>(l.density_map.mid),
                       static_cast<float>(l.density_map.amplitude), support));
    }

    // Reserves a density source record; its payload is appended later by fill_density().
    void density_record(const CDensity& d, const std::string& where) {
        check_int(where + ".type", d.type, CDensity::None, CDensity::Layer);
        if (d.type == CDensity::Profile || d.type == CDensity::Image) {
            check_int(where + ".period[0]", d.period.x, 1, limits::kMaxProfilePeriod);
            check_int(where + ".period[1]", d.period.y, 1, limits::kMaxProfilePeriod);
        }
        if (d.type == CDensity::Profile) {
            check_int(where + ".shapes", static_cast<long long>(d.shapes.size()), 0, limits::kMaxProfileShapes);
            out_.max_shapes = std::max(out_.max_shapes, static_cast<int>(d.shapes.size()));
        }
        if (d.type == CDensity::Image) {
            check_int(where + ".size[0]", d.size.x, 1, limits::kMaxProfileImage);
            check_int(where + ".size[1]", d.size.y, 1, limits::kMaxProfileImage);
            if (d.texels.size() != static_cast<size_t>(d.size.x) * static_cast<size_t>(d.size.y))
                fail(where + ".values", std::to_string(d.texels.size()) + " texels, expected size.x * size.y");
        }
        const bool periodic = d.type == CDensity::Profile || d.type == CDensity::Image;
        push(glm::vec4(f(d.type), d.value, periodic ? f(d.period.x) : 1.f, periodic ? f(d.period.y) : 1.f));
        push(glm::vec4(d.base, f(static_cast<int>(d.shapes.size())), f(d.size.x), f(d.size.y)));
        push(glm::vec4(0.f, f(d.type == CDensity::Layer ? d.layer : -1), 0.f, 0.f));
    }

    void fill_density(int record, const CDensity& d) {
        const int payload = size();
        if (d.type == CDensity::Profile) {
            for (const CShape& s : d.shapes) {
                push(glm::vec4(f(s.kind), s.center.x, s.center.y, s.amplitude));
                push(glm::vec4(s.inv_size.x, s.inv_size.y, s.cos_r, s.sin_r));
                push(glm::vec4(s.edge0, 0.f, 0.f, 0.f));
            }
        } else if (d.type == CDensity::Image) {
            for (size_t t = 0; t < d.texels.size(); t += 4) {
                glm::vec4 v(0.f);
                for (size_t c = 0; c < 4 && t + c < d.texels.size(); ++c) v[static_cast<int>(c)] = d.texels[t + c];
                push(v);
            }
        }
        out_.data[static_cast<size_t>(record + L::kDensityData)].x = f(payload);
    }

    void pack_spot(size_t i, const CSpot& sp) {
        const std::string w = layer_name(i);
        for (int e = 0; e < 4; ++e)  // exact in float; the shader maps g = M p / cell_size (docs/model.md section 1)
            check_int(w + ".lattice[" + std::to_string(e / 2) + "][" + std::to_string(e % 2) + "]", sp.lattice[e],
                      -limits::kMaxLatticeEntry, limits::kMaxLatticeEntry);
        check_int(w + ".cell_size", sp.cell_size, 1, limits::kMaxCellSize);
        check_int(w + ".period[0]", sp.period.x, 0, limits::kMaxTilePeriod);
        check_int(w + ".period[1]", sp.period.y, 0, limits::kMaxTilePeriod);
        check_int(w + ".distribution.type", sp.distribution, 0, 1);
        check_int(w + ".weights", sp.weights, 0, 3);
        check_int(w + ".kernel_select.mode", sp.select_mode, 0, 2);
        const int nk = static_cast<int>(sp.kernels.size());
        check_int(w + ".kernels", nk, 1, limits::kMaxKernels);
        // lcsn_eval_filtered convolves a one-kernel, fixed-frame layer's Gaussians once per point; any
        // other output layer needs the per-impulse convolution (LCSN_ENABLE_FILTER_PER_IMPULSE).
        if (tex_.layers[i].role == LayerRole::Output && (sp.rotation.range != 0.f || sp.scale.range != 0.f || nk != 1))
            out_.features |= L::kFeatureFilterPerImpulse;
        // A one-kernel output layer's Gaussians are read once per point (LCSN_KERNEL_HOIST); several
        // kernels need the per-impulse read (LCSN_ENABLE_KERNEL_PER_IMPULSE).
        if (tex_.layers[i].role == LayerRole::Output && nk != 1) out_.features |= L::kFeatureKernelPerImpulse;
        if (!(sp.support >= 0.f) || sp.support > static_cast<float>(limits::kMaxSupport) + 1e-3f)
            fail(w + ".support", std::to_string(sp.support) + " cells, expected at most " + std::to_string(limits::kMaxSupport));
        // Loop bounds the shader needs for this layer.
        int impulses = 0;
        if (sp.distribution == static_cast<int>(DistributionType::Jittered)) {
            check_int(w + ".distribution.subdivisions", sp.subdivisions, 1, limits::kMaxSubdivisions);
            impulses = sp.subdivisions * sp.subdivisions;
        } else {
            check_int(w + ".poisson table", static_cast<long long>(sp.poisson_table.size()), 0, limits::kMaxPoissonTable);
            check_int(w + ".poisson lo", sp.poisson_lo, 0, 1 << 16);
            impulses = sp.poisson_lo + static_cast<int>(sp.poisson_table.size());
            max_table_ = std::max(max_table_, static_cast<int>(sp.poisson_table.size()));
        }
        out_.max_impulses = std::max(out_.max_impulses, impulses);
        const float r = sp.support + kSupportMargin;
        out_.max_cell_span = std::max({out_.max_cell_span, cells_per_axis(r, sp.window_span.x), cells_per_axis(r, sp.window_span.y)});
        // Kernel indices must stay inside the bank.
        if (sp.select_mode == static_cast<int>(KernelSelectMode::Cell)) {
            if (sp.grid.x < 1 || sp.grid.y < 1 || static_cast<long long>(sp.grid.x) * sp.grid.y > nk)
                fail(w + ".kernel_select.grid", std::to_string(sp.grid.x) + "x" + std::to_string(sp.grid.y) +
                                                    " needs more kernels than the bank's " + std::to_string(nk));
        } else if (sp.select_mode == static_cast<int>(KernelSelectMode::Density) && nk < 2) {
            fail(w + ".kernel_select.mode", "density selection needs 2 kernels, the bank has " + std::to_string(nk));
        }
        for (int k = 0; k < nk; ++k) {
            const CKernel& ck = sp.kernels[static_cast<size_t>(k)];
            check_int(w + ".kernels[" + std::to_string(k) + "].gaussians", ck.count, 1, limits::kMaxGaussians);
            if (ck.first < 0 || static_cast<size_t>(ck.first + ck.count) > sp.gaussians.size())
                fail(w + ".kernels[" + std::to_string(k) + "]", "Gaussian range outside the layer's list");
            out_.max_gaussians = std::max(out_.max_gaussians, ck.count);
        }

        const int rec = size();
        common(i, tex_.layers[i], 0, sp.cell_size, sp.mean, sp.stddev, sp.support);
        push(glm::vec4(f(sp.period.x), f(sp.period.y), sp.m_max, sp.alpha));
        push(glm::vec4(sp.beta, f(sp.weights), f(sp.distribution), f(sp.subdivisions)));
        push(glm::vec4(sp.jitter, f(sp.poisson_lo), f(static_cast<int>(sp.poisson_table.size())), 0.f));
        push(glm::vec4(f(sp.select_mode), f(sp.grid.x), f(sp.grid.y), f(nk)));
        push(glm::vec4(0.f, sp.rotation.min, sp.rotation.range, f(sp.rotation.layer)));
        push(glm::vec4(sp.scale.min, sp.scale.range, f(sp.scale.layer), 0.f));
        density_record(sp.density, w + ".density");
        density_record(sp.select_density, w + ".kernel_select.density");
        push(glm::vec4(f(sp.lattice[0]), f(sp.lattice[1]), f(sp.lattice[2]), f(sp.lattice[3])));
        push(glm::vec4(sp.filter_campbell, sp.filter_field, sp.filter_field_freq2, sp.filter_floor));  // FILTER
        push(glm::vec4(sp.support_center, sp.support_sigma, 0.f, 0.f));                                 // FILTER_SUPPORT
        push(glm::vec4(sp.window_lo.x, sp.window_lo.y, sp.window_span.x, sp.window_span.y));          // WINDOW
        if (size() - rec != L::kSpotSize) fail(w, "internal error: spot record size");

        // Payloads.
        auto& d = out_.data;
        d[static_cast<size_t>(rec + L::kSpotPoisson)].w = f(size());
        for (size_t k = 0; k < sp.poisson_table.size(); k += 2) {
            const uint32_t a = sp.poisson_table[k];
            const uint32_t b = k + 1 < sp.poisson_table.size() ? sp.poisson_table[k + 1] : 0xffffffffu;
            push(glm::vec4(hi16(a), lo16(a), hi16(b), lo16(b)));
        }
        fill_density(rec + L::kSpotDensity, sp.density);
        fill_density(rec + L::kSpotSelectDensity, sp.select_density);
        const int table = size();
        out_.data[static_cast<size_t>(rec + L::kSpotRotation)].x = f(table);
        for (int k = 0; k < nk; k += 2) push(glm::vec4(0.f));
        for (int k = 0; k < nk; ++k) {
            const CKernel& ck = sp.kernels[static_cast<size_t>(k)];
            const int block = size();
            for (int g = 0; g < ck.count; g += 2) {
                const CGaussian& a = sp.gaussians[static_cast<size_t>(ck.first + g)];
                const CGaussian b = g + 1 < ck.count ? sp.gaussians[static_cast<size_t>(ck.first + g + 1)] : CGaussian{};
                push(glm::vec4(a.amp, a.center.x, a.center.y, a.pxx));
                push(glm::vec4(b.amp, b.center.x, b.center.y, b.pxx));
                push(glm::vec4(a.pxy, a.pyy, b.pxy, b.pyy));
            }
            glm::vec4& t = out_.data[static_cast<size_t>(table + k / 2)];
            t[(k % 2) * 2] = f(block);
            t[(k % 2) * 2 + 1] = f(ck.count);
        }
    }

    void pack_lrp(size_t i, const CLrp& lr) {
        const std::string w = layer_name(i);
        const int ns = static_cast<int>(lr.strata.size());
        check_int(w + ".strata", ns, 1, limits::kMaxStrata);
        out_.features |= L::kFeatureLrp;
        out_.max_strata = std::max(out_.max_strata, ns);
        const int rec = size();
        common(i, tex_.layers[i], 1, ns, lr.mean, lr.stddev, 0.f);
        for (int s = 0; s < ns; ++s) {
            const CLrpStratum& st = lr.strata[static_cast<size_t>(s)];
            const std::string ws = w + ".strata[" + std::to_string(s) + "]";
            check_int(ws + ".cell_size", st.cell_size, 1, limits::kMaxCellSize);
            check_int(ws + ".cosines", st.cosines, 1, limits::kMaxCosines);
            check_int(ws + ".frequencies", static_cast<long long>(st.freqs.size()), 1, limits::kMaxFrequencies);
            check_int(ws + ".period[0]", st.period.x, 0, limits::kMaxTilePeriod);
            check_int(ws + ".period[1]", st.period.y, 0, limits::kMaxTilePeriod);
            out_.max_cosines = std::max(out_.max_cosines, st.cosines);
            max_freqs_ = std::max(max_freqs_, static_cast<int>(st.freqs.size()));
            push(glm::vec4(f(st.cell_size), f(st.period.x), f(st.period.y), f(st.cosines)));
            push(glm::vec4(0.f, f(static_cast<int>(st.freqs.size())), st.min_freq2, 0.f));
        }
        for (int s = 0; s < ns; ++s) {
            const CLrpStratum& st = lr.strata[static_cast<size_t>(s)];
            out_.data[static_cast<size_t>(rec + L::kLrpStrata + L::kLrpStratumSize * s + 1)].x = f(size());
            for (const glm::vec3& fr : st.freqs) push(glm::vec4(fr.x, fr.y, fr.z, 0.f));
        }
    }

    const CompiledTexture& tex_;
    GpuData out_;
    int max_freqs_ = 0;
    int max_table_ = 0;
};

}  // namespace

GpuData pack_gpu_data(const CompiledTexture& tex) { return Packer(tex).run(); }

std::vector<glm::vec4> pack_gpu(const CompiledTexture& tex) { return pack_gpu_data(tex).data; }

std::vector<float> gpu_texture_texels(const GpuData& gpu) {
    std::vector<float> t(static_cast<size_t>(gpu.width) * static_cast<size_t>(gpu.height) * 4u, 0.f);
    for (size_t i = 0; i < gpu.data.size(); ++i)
        for (int c = 0; c < 4; ++c) t[i * 4 + static_cast<size_t>(c)] = gpu.data[i][c];
    return t;
}

std::string describe_gpu_data(const GpuData& gpu) {
    // Driven by the schema's field table (gpu_layout::kFields, from shaderlib/src/layout.json): one line
    // per vec4 of the header and of every layer record, named by its shader constant.
    namespace L = gpu_layout;
    std::ostringstream o;
    const auto& d = gpu.data;
    const auto line = [&](int i, const std::string& name, const char* const xyzw[4], const std::string& indent) {
        if (i < 0 || static_cast<size_t>(i) >= d.size()) {
            o << indent << "[" << i << "] outside the array (" << d.size() << " vec4)\n";
            return;
        }
        const glm::vec4& x = d[static_cast<size_t>(i)];
        o << indent << "[" << i << "] (" << x.x << ", " << x.y << ", " << x.z << ", " << x.w << ") " << name << ": "
          << xyzw[0] << ", " << xyzw[1] << ", " << xyzw[2] << ", " << xyzw[3] << "\n";
    };
    // The fields of record `record` at `base`; sub-records (density sources) expanded.
    const auto record = [&](const std::string& rec, int base, const std::string& indent, const auto& self) -> void {
        for (const L::Field& f : L::kFields) {
            if (rec != f.record) continue;
            if (*f.sub) {
                for (int k = 0; k < f.span; k += L::kDensitySize) self(f.sub, base + f.at + k, indent, self);
                continue;
            }
            for (int k = 0; k < f.span; ++k)
                line(base + f.at + k, f.span > 1 ? std::string(f.name) + " + " + std::to_string(k) : std::string(f.name), f.xyzw,
                     indent);
        }
    };
    const auto word = [](float hi, float lo) {
        return (static_cast<uint32_t>(hi) << 16u) | static_cast<uint32_t>(lo);
    };
    o << "lcsn GPU data: " << d.size() << " vec4 (" << d.size() * 16 << " bytes), texture " << gpu.width << "x"
      << gpu.height << "\n";
    if (d.size() < static_cast<size_t>(L::kHeaderSize)) return o.str();
    record("HDR", 0, "", record);
    const int n = std::min(static_cast<int>(d[L::kHeaderInfo].y), limits::kMaxLayers);
    for (int i = 0; i < n; ++i) {
        const int rec = static_cast<int>(d[static_cast<size_t>(L::kHeaderLayers + i / 4)][i % 4]);
        if (rec < 0 || static_cast<size_t>(rec + L::kLayerNorm) >= d.size()) {
            o << "layer " << i << " at " << rec << ": outside the array\n";
            continue;
        }
        const bool spot = static_cast<int>(d[static_cast<size_t>(rec + L::kLayerKind)].x) == L::kLayerSpot;
        const glm::vec4 s = d[static_cast<size_t>(rec + L::kLayerSeed)];
        o << "layer " << i << " at " << rec << ": " << (spot ? "spot" : "lrp") << ", seed " << word(s.x, s.y) << "\n";
        record("REC", rec, "  ", record);
        if (spot) {
            record("REC_SPOT", rec, "  ", record);
            continue;
        }
        const int strata = std::min(static_cast<int>(d[static_cast<size_t>(rec + L::kLayerKind)].w), limits::kMaxStrata);
        for (int st = 0; st < strata; ++st) {
            o << "  stratum " << st << "\n";
            record("REC_LRP", rec + L::kLrpStratumSize * st, "  ", record);
        }
    }
    return o.str();
}

}  // namespace lcsn
