// `lcsn info ASSET`: what an asset holds, its closed-form statistics and what it costs to evaluate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/moments.hpp"

namespace lcsn::cli {
namespace {

using Json = nlohmann::ordered_json;

const char* role_name(LayerRole r) { return r == LayerRole::Output ? "output" : "density"; }

std::string num(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

std::string pad(const std::string& s, size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }

}  // namespace

int cells_visited_per_point(const CSpot& sp) {
    // The point evaluator visits, per axis, the cells whose impulse window comes within
    // r = support + kSupportMargin of the point: at most cells_per_axis (ceil(2r) + 1 for the whole cell).
    const float r = sp.support + kSupportMargin;
    return cells_per_axis(r, sp.window_span.x) * cells_per_axis(r, sp.window_span.y);
}

nlohmann::ordered_json texture_info(const CompiledTexture& tex) {
    const Texture& t = tex.source;
    Json j;
    j["name"] = t.name;
    j["description"] = t.description;
    j["seed"] = t.seed;
    if (t.tile_period.x > 0 || t.tile_period.y > 0)
        j["tile_period"] = {t.tile_period.x, t.tile_period.y};
    else
        j["tile_period"] = nullptr;
    j["output_map"] = {{"mid", t.output.mid}, {"amplitude", t.output.amplitude}, {"clamp", t.output.clamp}};
    Json layers = Json::array();
    int total_gaussians = 0, output_layers = 0, density_layers = 0, total_cells = 0, total_cos = 0;
    double total_evals = 0.0;
    for (size_t i = 0; i < tex.layers.size(); ++i) {
        const CLayer& cl = tex.layers[i];
        const LayerMoments m = layer_moments(tex, static_cast<int>(i));
        const bool rendered = cl.role == LayerRole::Output && cl.weight > 0.0;
        Json l;
        l["index"] = static_cast<int>(i);
        if (const auto* sl = std::get_if<SpotLayer>(&t.layers[i])) {
            const CSpot& sp = std::get<CSpot>(cl.body);
            l["type"] = "spot";
            l["name"] = sl->name;
            l["role"] = role_name(cl.role);
            l["weight"] = cl.weight;
            l["cell_size"] = sp.cell_size;
            if (sp.affine)  // the affine lattice M (g = M p / cell_size); absent: the square lattice
                l["lattice"] = {{sp.lattice[0], sp.lattice[1]}, {sp.lattice[2], sp.lattice[3]}};
            Json d;
            d["type"] = sl->distribution.type == DistributionType::Jittered ? "jittered" : "poisson";
            d["impulses_per_cell"] = m.impulses_per_cell;
            if (sl->distribution.type == DistributionType::Jittered) {
                d["subdivisions"] = sl->distribution.subdivisions;
                d["jitter"] = sl->distribution.jitter;
                d["impulses_drawn_per_cell"] = m.impulses_per_cell;
            } else {
                d["mean"] = sl->distribution.mean;
                // The impulse window (docs/model.md section 3): where the keep density can be above 0.
                d["window"] = {{"lo", {sp.window_lo.x, sp.window_lo.y}}, {"span", {sp.window_span.x, sp.window_span.y}}};
                d["impulses_drawn_per_cell"] =
                    m.impulses_per_cell * static_cast<double>(sp.window_span.x) * static_cast<double>(sp.window_span.y);
            }
            l["distribution"] = d;
            int gmax = 0;
            for (const CKernel& k : sp.kernels) gmax = std::max(gmax, k.count);
            l["kernels"] = static_cast<int>(sp.kernels.size());
            l["gaussians"] = static_cast<int>(sp.gaussians.size());
            l["gaussians_per_kernel_max"] = gmax;
            l["support_cells"] = sp.support;
            const int cells = cells_visited_per_point(sp);
            l["cells_visited_per_point"] = cells;
            l["mean"] = m.mean;
            l["variance"] = m.variance;
            l["exact"] = m.exact;
            l["keep_fraction"] = m.keep_fraction;
            l["gaussian_evals_per_pixel"] = m.gaussian_evals;
            total_gaussians += static_cast<int>(sp.gaussians.size());
            if (rendered) {
                total_evals += m.gaussian_evals;
                total_cells += cells;
            }
        } else {
            const LrpLayer& ll = std::get<LrpLayer>(t.layers[i]);
            const CLrp& lr = std::get<CLrp>(cl.body);
            l["type"] = "lrp";
            l["name"] = ll.name;
            l["role"] = role_name(cl.role);
            l["weight"] = cl.weight;
            Json strata = Json::array();
            int cos = 0;
            for (const CLrpStratum& st : lr.strata) {
                strata.push_back({{"cell_size", st.cell_size},
                                  {"cosines", st.cosines},
                                  {"frequencies", static_cast<int>(st.freqs.size())}});
                cos += 4 * st.cosines;  // 2 x 2 windowed cells per point
            }
            l["strata"] = strata;
            l["cells_visited_per_point"] = 4 * static_cast<int>(lr.strata.size());
            l["cosine_evals_per_pixel"] = cos;
            l["mean"] = m.mean;
            l["variance"] = m.variance;
            l["exact"] = m.exact;
            l["keep_fraction"] = m.keep_fraction;
            l["gaussian_evals_per_pixel"] = 0.0;
            if (rendered) {
                total_cells += 4 * static_cast<int>(lr.strata.size());
                total_cos += cos;
            }
        }
        (cl.role == LayerRole::Output ? output_layers : density_layers)++;
        layers.push_back(l);
    }
    j["layers"] = layers;
    j["totals"] = {{"layers", static_cast<int>(tex.layers.size())},
                   {"output_layers", output_layers},
                   {"density_layers", density_layers},
                   {"gaussians", total_gaussians},
                   // Over the rendered (output, weight > 0) layers; density layers cost per impulse instead.
                   {"gaussian_evals_per_pixel", total_evals},
                   {"cosine_evals_per_pixel", total_cos},
                   {"cells_visited_per_point", total_cells}};
    return j;
}

namespace {

struct InfoArgs {
    std::string asset;
    bool json = false;
};

int info(const InfoArgs& a) {
    const Texture texture = load_asset(a.asset);
    CompiledTexture tex;
    try {
        tex = compile(texture);
    } catch (const std::exception& e) {
        throw InputError(a.asset + ": " + e.what());
    }
    Json info = texture_info(tex);
    if (a.json) {
        Json j;
        j["command"] = "info";
        j["asset"] = a.asset;
        for (auto it = info.begin(); it != info.end(); ++it) j[it.key()] = it.value();
        std::cout << j.dump() << std::endl;
        return kExitOk;
    }

    std::ostringstream o;
    o << "asset        " << a.asset << "\n";
    o << "name         " << (texture.name.empty() ? "(none)" : texture.name) << "\n";
    if (!texture.description.empty()) o << "description  " << texture.description << "\n";
    o << "seed         " << texture.seed << "\n";
    o << "tile period  "
      << (texture.tile_period.x > 0 || texture.tile_period.y > 0
              ? std::to_string(texture.tile_period.x) + " x " + std::to_string(texture.tile_period.y) + " texture units"
              : std::string("none (not tileable)"))
      << "\n";
    o << "output map   mid " << num(texture.output.mid) << ", amplitude " << num(texture.output.amplitude)
      << " per sigma, clamp " << (texture.output.clamp ? "yes" : "no") << "\n\n";

    // One row per layer.
    const std::vector<std::string> head = {"#",     "type",  "role",     "weight", "cell", "distribution",
                                           "kern",  "gauss", "max/kern", "R",      "cells", "mean",
                                           "variance", "exact", "keep", "evals/px"};
    std::vector<std::vector<std::string>> rows;
    for (const auto& l : info["layers"]) {
        std::vector<std::string> r;
        r.push_back(std::to_string(l["index"].get<int>()));
        r.push_back(l["type"].get<std::string>());
        r.push_back(l["role"].get<std::string>());
        r.push_back(num(l["weight"].get<double>()));
        if (l["type"] == "spot") {
            r.push_back(std::to_string(l["cell_size"].get<int>()));
            const Json& dist = l["distribution"];
            std::string ds = dist["type"].get<std::string>() + " " + num(dist["impulses_per_cell"].get<double>()) + "/cell";
            if (dist.contains("window") && dist["impulses_drawn_per_cell"].get<double>() < dist["impulses_per_cell"].get<double>())
                ds += " (" + num(dist["impulses_drawn_per_cell"].get<double>(), 3) + " drawn in a window)";
            r.push_back(ds);
            r.push_back(std::to_string(l["kernels"].get<int>()));
            r.push_back(std::to_string(l["gaussians"].get<int>()));
            r.push_back(std::to_string(l["gaussians_per_kernel_max"].get<int>()));
            r.push_back(num(l["support_cells"].get<double>(), 3));
        } else {
            std::string cells;
            for (const auto& st : l["strata"]) cells += (cells.empty() ? "" : ",") + std::to_string(st["cell_size"].get<int>());
            r.push_back(cells);
            r.push_back(std::to_string(l["strata"].size()) + " strata, " +
                        std::to_string(l["cosine_evals_per_pixel"].get<int>()) + " cos/px");
            r.insert(r.end(), {"-", "-", "-", "-"});
        }
        r.push_back(std::to_string(l["cells_visited_per_point"].get<int>()));
        r.push_back(num(l["mean"].get<double>()));
        r.push_back(num(l["variance"].get<double>()));
        r.push_back(l["exact"].get<bool>() ? "yes" : "approx");
        r.push_back(num(l["keep_fraction"].get<double>()));
        r.push_back(l["type"] == "spot" ? num(l["gaussian_evals_per_pixel"].get<double>()) : "-");
        rows.push_back(r);
    }
    std::vector<size_t> width(head.size());
    for (size_t c = 0; c < head.size(); ++c) {
        width[c] = head[c].size();
        for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
    }
    const auto line = [&](const std::vector<std::string>& r) {
        std::string s;
        for (size_t c = 0; c < r.size(); ++c) s += (c ? "  " : "") + pad(r[c], width[c]);
        while (!s.empty() && s.back() == ' ') s.pop_back();
        o << s << "\n";
    };
    line(head);
    for (const auto& r : rows) line(r);
    const Json& tot = info["totals"];
    o << "\ntotals       " << tot["layers"].get<int>() << " layers (" << tot["output_layers"].get<int>() << " output, "
      << tot["density_layers"].get<int>() << " density), " << tot["gaussians"].get<int>() << " Gaussians\n";
    o << "cost/pixel   " << num(tot["gaussian_evals_per_pixel"].get<double>()) << " Gaussian evaluations (splat), "
      << tot["cosine_evals_per_pixel"].get<int>() << " cosines, " << tot["cells_visited_per_point"].get<int>()
      << " cells visited by the point evaluator (rendered layers)\n";
    o << "\nR: support radius in layer cells; cells: cells the point evaluator visits per point, (ceil(2R)+1)^2\n"
         "for the whole cell (fewer with an impulse window: Poisson impulses drawn only where the density can be\n"
         "above 0); "
         "mean, variance: closed-form statistics of the raw layer value; evals/px: expected (impulse, Gaussian)\n"
         "pairs covering a point, the splat renderer's cost per pixel.\n";
    std::cout << o.str();
    return kExitOk;
}

}  // namespace

int cmd_info(int argc, char** argv) {
    CLI::App app{command_summary("info"), "lcsn info"};
    app.footer(kMainFooter);
    InfoArgs ia;
    app.add_option("asset", ia.asset, "The .lcsn.json asset")->required();
    app.add_flag("--json", ia.json, "Print one JSON object on one line on stdout");
    if (const int exit_code = parse_command_line(app, argc, argv, "info"); exit_code >= 0) return exit_code;
    return run_command(app, "info", [&] { return info(ia); });
}

}  // namespace lcsn::cli
