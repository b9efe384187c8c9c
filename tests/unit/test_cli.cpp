// The `lcsn` command line, run as a separate process (LCSN_CLI) in a fresh temporary folder per test,
// plus the image I/O it relies on (write_image / read_image).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/render.hpp"

namespace fs = std::filesystem;

namespace {

// A Poisson spot layer with two Gaussians (one dark) and an LRP layer.
const char* kAsset = R"({
  "format": "lcsn", "version": 1, "name": "cli-test", "description": "two layers", "seed": 3,
  "layers": [
    {"type": "spot", "cell_size": 1, "distribution": {"type": "poisson", "mean": 4},
     "kernels": [{"gaussians": [{"sigma": [0.1, 0.2], "center": [0.1, 0.0], "rotation": 0.3},
                                {"amplitude": -0.5, "sigma": [0.05, 0.05]}]}]},
    {"type": "lrp", "weight": 0.5,
     "strata": [{"cell_size": 2, "cosines": 4, "frequencies": [{"f": [0.5, 0.25]}, {"f": [1.0, 0.0]}]}]}
  ]
})";

// The same asset with a negative sigma.
const char* kBadAsset = R"({
  "format": "lcsn", "version": 1, "name": "bad",
  "layers": [
    {"type": "spot", "kernels": [{"gaussians": [{"sigma": [-2, 0.2]}]}]}
  ]
})";

struct CmdResult {
    int rc = -1;
    std::string out, err;
};

std::string read_text(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

// A fresh folder per test: work/ is the command's current folder (it holds only what the test and the
// command write there), stdout and stderr are captured beside it.
class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "lcsn-cli-XXXXXX").string();
        ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
        root_ = tmpl;
        work_ = root_ / "work";
        fs::create_directory(work_);
        write_text(work_ / "a.lcsn.json", kAsset);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }

    // Runs `lcsn ARGS` for every entry, all at once (process start-up dominates these short runs), in work/.
    std::vector<CmdResult> run_all(const std::vector<std::string>& args) const {
        std::string script = "cd '" + work_.string() + "' || exit 99\n";
        for (size_t i = 0; i < args.size(); ++i) {
            const std::string n = std::to_string(i), r = root_.string();
            script += "{ '" LCSN_CLI "' " + args[i] + " >'" + r + "/out." + n + "' 2>'" + r + "/err." + n +
                      "'; echo $? >'" + r + "/rc." + n + "'; } &\n";
        }
        script += "wait\n";
        write_text(root_ / "run.sh", script);
        const int status = std::system(("sh '" + (root_ / "run.sh").string() + "'").c_str());
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << script;
        std::vector<CmdResult> out(args.size());
        for (size_t i = 0; i < args.size(); ++i) {
            const std::string n = std::to_string(i);
            const std::string rc = read_text(root_ / ("rc." + n));
            out[i].rc = rc.empty() ? -1 : std::stoi(rc);
            out[i].out = read_text(root_ / ("out." + n));
            out[i].err = read_text(root_ / ("err." + n));
        }
        return out;
    }
    CmdResult run(const std::string& args) const { return run_all({args})[0]; }

    std::set<std::string> files() const {
        std::set<std::string> s;
        for (const auto& e : fs::directory_iterator(work_)) s.insert(e.path().filename().string());
        return s;
    }

    // Nothing but the assets the test wrote (no output, no temporary file).
    void expect_only(const std::set<std::string>& expected) const { EXPECT_EQ(files(), expected); }

    lcsn::Image reference(int w, int h, double scale, lcsn::Channel channel, bool splat = true) const {
        const lcsn::CompiledTexture tex = lcsn::compile(lcsn::parse_asset(kAsset, "a.lcsn.json"));
        lcsn::RenderParams rp;
        rp.width = w;
        rp.height = h;
        rp.scale = scale;
        rp.channel = channel;
        rp.splat = splat;
        rp.threads = 1;
        return lcsn::render(tex, rp);
    }

    fs::path root_, work_;
};

float clamp01(float v) { return std::min(std::max(v, 0.f), 1.f); }

double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
    double m = 0.0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(double(a[i]) - b[i]));
    return m;
}

nlohmann::json parse_line(const std::string& text) {
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    return nlohmann::json::parse(text);
}

}  // namespace

// ---- write_image / read_image, in process ----

TEST_F(Cli, ImageRoundTripEveryFormat) {
    const lcsn::Image v = reference(24, 16, 0.1, lcsn::Channel::Value);
    const lcsn::Image g = reference(24, 16, 0.1, lcsn::Channel::Gradient);
    const lcsn::Image n = reference(24, 16, 0.1, lcsn::Channel::Normal);
    struct Case {
        const char* file;
        int bits;
        double tolerance;  // against the raw samples (float) or the clamped, encoded ones (integer)
        bool raw;
    };
    const Case cases[] = {{"a8.png", 0, 0.5 / 255, false},      {"a16.png", 16, 0.5 / 65535, false},
                          {"af.exr", 0, 0.0, true},             {"ah.exr", 16, 1e-3, true},
                          {"a8.tif", 8, 0.5 / 255, false},      {"a16.tiff", 16, 0.5 / 65535, false},
                          {"af.TIF", 32, 0.0, true}};
    for (const Case& c : cases) {
        for (const lcsn::Image* img : {&v, &g, &n}) {
            SCOPED_TRACE(std::string(c.file) + " channels " + std::to_string(img->channels));
            const std::string path = (work_ / c.file).string();
            lcsn::WriteOptions wo;
            wo.bits = c.bits;
            lcsn::WriteReport rep;
            lcsn::write_image(*img, path, wo, &rep);
            const lcsn::Image back = lcsn::read_image(path);
            ASSERT_EQ(back.width, 24);
            ASSERT_EQ(back.height, 16);
            // What the file should hold.
            std::vector<float> want;
            if (c.raw) {
                want = img->pixels;
                EXPECT_TRUE(rep.float_data);
                EXPECT_FALSE(rep.gradient_encoded);
            } else if (img->channels == 2) {
                EXPECT_TRUE(rep.gradient_encoded);
                EXPECT_DOUBLE_EQ(rep.gradient_scale, lcsn::default_gradient_scale(*img));
                for (size_t i = 0; i < img->pixels.size(); i += 2) {
                    want.push_back(clamp01(static_cast<float>(0.5 + rep.gradient_scale * img->pixels[i])));
                    want.push_back(clamp01(static_cast<float>(0.5 + rep.gradient_scale * img->pixels[i + 1])));
                    want.push_back(0.f);
                }
            } else {
                for (float x : img->pixels) want.push_back(clamp01(x));
            }
            ASSERT_EQ(back.channels, c.raw ? img->channels : img->channels == 2 ? 3 : img->channels);
            if (c.raw && c.bits == 16) {  // half: 11 significant bits
                for (size_t i = 0; i < want.size(); ++i)
                    ASSERT_NEAR(back.pixels[i], want[i], 1e-3 * std::max(1.0, std::fabs(double(want[i])))) << i;
            } else {
                EXPECT_LE(max_abs_diff(back.pixels, want), c.tolerance + 1e-6);
            }
        }
    }
    // The default gradient scale maps the largest component to exactly 0 or 1.
    double gmax = 0.0;
    for (float x : g.pixels) gmax = std::max(gmax, std::fabs(double(x)));
    EXPECT_NEAR(lcsn::default_gradient_scale(g), 0.5 / gmax, 1e-9);
}

TEST_F(Cli, ImageWriteFailureLeavesNothing) {
    lcsn::Image img;
    img.width = 4;
    img.height = 2;
    img.channels = 1;
    img.pixels.assign(8, 0.25f);
    // The destination is a non-empty folder: the temporary file is written, the rename fails.
    fs::create_directory(work_ / "d.png");
    write_text(work_ / "d.png" / "keep", "x");
    try {
        lcsn::write_image(img, (work_ / "d.png").string());
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("d.png"), std::string::npos) << e.what();
    }
    // A missing folder.
    EXPECT_THROW(lcsn::write_image(img, (work_ / "nope" / "x.exr").string()), std::runtime_error);
    // An unsupported extension or bit depth.
    try {
        lcsn::write_image(img, (work_ / "x.bmp").string());
        ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(".bmp"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(".tiff"), std::string::npos) << e.what();
    }
    lcsn::WriteOptions wo;
    wo.bits = 8;
    EXPECT_THROW(lcsn::write_image(img, (work_ / "x.exr").string(), wo), std::invalid_argument);
    wo.bits = 32;
    EXPECT_THROW(lcsn::write_image(img, (work_ / "x.png").string(), wo), std::invalid_argument);
    EXPECT_THROW(lcsn::read_image((work_ / "x.exr").string()), std::runtime_error);
    expect_only({"a.lcsn.json", "d.png"});
    // Integer formats clamp (and map NaN to 0).
    img.pixels = {-1.f, 0.f, 0.5f, 1.f, 2.f, NAN, 0.25f, 0.75f};
    lcsn::write_image(img, (work_ / "c.png").string());
    const lcsn::Image back = lcsn::read_image((work_ / "c.png").string());
    const std::vector<float> want = {0.f, 0.f, 128.f / 255, 1.f, 1.f, 0.f, 64.f / 255, 191.f / 255};
    EXPECT_LE(max_abs_diff(back.pixels, want), 1e-6);
    expect_only({"a.lcsn.json", "d.png", "c.png"});
}

// ---- the command line ----

TEST_F(Cli, RenderFormats) {
    const std::string common = " --size 40x24 --scale 0.05";
    const std::vector<CmdResult> r = run_all({"render a.lcsn.json -o out.png --json" + common,
                                              "render a.lcsn.json -o o16.png --bits 16" + common,
                                              "render a.lcsn.json -o o.exr" + common,
                                              "render a.lcsn.json -o o8.tif" + common,
                                              "render a.lcsn.json -o of.tiff --bits 32" + common});
    for (const CmdResult& c : r) ASSERT_EQ(c.rc, 0) << c.err;
    const lcsn::Image ref = reference(40, 24, 0.05, lcsn::Channel::Value);
    std::vector<float> clamped(ref.pixels);
    for (float& x : clamped) x = clamp01(x);
    struct Check {
        const char* file;
        const std::vector<float>* want;
        double tolerance;
    };
    const Check checks[] = {{"out.png", &clamped, 0.5 / 255},
                            {"o16.png", &clamped, 0.5 / 65535},
                            {"o.exr", &ref.pixels, 0.0},  // the float EXR is the in-memory render
                            {"o8.tif", &clamped, 0.5 / 255},
                            {"of.tiff", &ref.pixels, 0.0}};
    for (const Check& c : checks) {
        SCOPED_TRACE(c.file);
        const lcsn::Image img = lcsn::read_image((work_ / c.file).string());
        ASSERT_EQ(img.width, 40);
        ASSERT_EQ(img.height, 24);
        ASSERT_EQ(img.channels, 1);
        EXPECT_LE(max_abs_diff(img.pixels, *c.want), c.tolerance + 1e-6);
    }
    // This asset is not clamped: the float EXR keeps values outside [0, 1].
    EXPECT_TRUE(std::any_of(ref.pixels.begin(), ref.pixels.end(), [](float x) { return x < 0.f || x > 1.f; }));

    // --json: one line with the fields.
    const nlohmann::json j = parse_line(r[0].out);
    for (const char* k : {"command", "asset", "output", "width", "height", "channel", "threads", "seconds", "mpix_per_s",
                          "gaussian_evals_per_pixel", "min", "max", "mean"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["command"], "render");
    EXPECT_EQ(j["asset"], "a.lcsn.json");
    EXPECT_EQ(j["output"], "out.png");
    EXPECT_EQ(j["width"], 40);
    EXPECT_EQ(j["height"], 24);
    EXPECT_EQ(j["channel"], "value");
    EXPECT_GE(j["threads"].get<int>(), 1);
    EXPECT_GT(j["gaussian_evals_per_pixel"].get<double>(), 0.0);
    const auto mm = std::minmax_element(ref.pixels.begin(), ref.pixels.end());
    EXPECT_DOUBLE_EQ(j["min"].get<double>(), *mm.first);
    EXPECT_DOUBLE_EQ(j["max"].get<double>(), *mm.second);
    EXPECT_TRUE(r[0].err.empty()) << r[0].err;  // no progress bar: stderr is not a terminal
    // Without --json: one human line.
    EXPECT_EQ(std::count(r[1].out.begin(), r[1].out.end(), '\n'), 1) << r[1].out;
    EXPECT_NE(r[1].out.find("o16.png"), std::string::npos);
    expect_only({"a.lcsn.json", "out.png", "o16.png", "o.exr", "o8.tif", "of.tiff"});
}

TEST_F(Cli, GradientAndNormalChannels) {
    const std::string common = " --size 32x16 --scale 0.1";
    const std::vector<CmdResult> r = run_all({"render a.lcsn.json -o g.exr --channel gradient" + common,
                                              "render a.lcsn.json -o n.exr --channel normal --bump 0.5" + common,
                                              "render a.lcsn.json -o g.png --channel gradient --json" + common});
    for (const CmdResult& c : r) ASSERT_EQ(c.rc, 0) << c.err;
    const lcsn::Image g = lcsn::read_image((work_ / "g.exr").string());
    EXPECT_EQ(g.channels, 2);
    const lcsn::Image gref = reference(32, 16, 0.1, lcsn::Channel::Gradient);
    EXPECT_LE(max_abs_diff(g.pixels, gref.pixels), 1e-6);

    const lcsn::Image n = lcsn::read_image((work_ / "n.exr").string());
    EXPECT_EQ(n.channels, 3);
    for (size_t i = 0; i < n.pixels.size(); i += 3) {
        const double x = 2.0 * n.pixels[i] - 1, y = 2.0 * n.pixels[i + 1] - 1, z = 2.0 * n.pixels[i + 2] - 1;
        ASSERT_NEAR(x * x + y * y + z * z, 1.0, 1e-5);
        ASSERT_GT(z, 0.0);
        // --bump 0.5: N ~ (-0.5 g, 1).
        const size_t p = i / 3;
        ASSERT_NEAR(x / z, -0.5 * gref.pixels[2 * p], 1e-3 * (1.0 + std::fabs(gref.pixels[2 * p])));
    }

    // Integer formats: RG = 0.5 + s g, B = 0, with the scale reported.
    const nlohmann::json j = parse_line(r[2].out);
    EXPECT_EQ(j["channel"], "gradient");
    ASSERT_TRUE(j.contains("gradient_scale"));
    const double s = j["gradient_scale"].get<double>();
    EXPECT_NEAR(s, lcsn::default_gradient_scale(gref), 1e-9 * s);
    const lcsn::Image gp = lcsn::read_image((work_ / "g.png").string());
    ASSERT_EQ(gp.channels, 3);
    for (size_t i = 0; i < gref.pixels.size() / 2; ++i) {
        ASSERT_NEAR(gp.pixels[3 * i + 0], 0.5 + s * gref.pixels[2 * i + 0], 0.5 / 255 + 1e-6);
        ASSERT_NEAR(gp.pixels[3 * i + 1], 0.5 + s * gref.pixels[2 * i + 1], 0.5 / 255 + 1e-6);
        ASSERT_EQ(gp.pixels[3 * i + 2], 0.f);
    }
    expect_only({"a.lcsn.json", "g.exr", "n.exr", "g.png"});
}

TEST_F(Cli, ReferenceRenderer) {
    const CmdResult r = run("render a.lcsn.json -o p.exr --size 24x24 --scale 0.1 --reference --json");
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_EQ(parse_line(r.out)["renderer"], "point");
    const lcsn::Image p = lcsn::read_image((work_ / "p.exr").string());
    EXPECT_EQ(p.pixels, reference(24, 24, 0.1, lcsn::Channel::Value, false).pixels);
    EXPECT_LE(max_abs_diff(p.pixels, reference(24, 24, 0.1, lcsn::Channel::Value).pixels), 1e-4);
}

// --filter renders evaluate_filtered per pixel (footprint (scale, 0), (0, scale)), --perspective the
// tilted plane and --supersample the averaged point samples; bad values exit 1 (out of range) or 2
// (usage) with the option and the value named, and write nothing.
TEST_F(Cli, FilterPerspectiveSupersample) {
    write_text(work_ / "out.exr", "previous contents");
    const std::vector<CmdResult> r = run_all({
        "render a.lcsn.json -o f.exr --size 20x16 --scale 0.3 --filter --filter-sigma 0.7 --json",
        "render a.lcsn.json -o t.exr --size 20x16 --scale 0.05 --perspective 50 --filter",
        "render a.lcsn.json -o s.exr --size 12x10 --scale 0.05 --perspective 40 --supersample 3",
        "render a.lcsn.json -o out.exr --filter --filter-sigma -1",
        "render a.lcsn.json -o out.exr --filter --filter-sigma nan",
        "render a.lcsn.json -o out.exr --filter --filter-sigma inf",
        "render a.lcsn.json -o out.exr --perspective 70",
        "render a.lcsn.json -o out.exr --filter-sigma 0.5",
        "render a.lcsn.json -o out.exr --filter --supersample 4",
        "render a.lcsn.json -o out.exr --supersample 2 --backend gl",
    });
    ASSERT_EQ(r[0].rc, 0) << r[0].err;
    const nlohmann::json j = parse_line(r[0].out);
    EXPECT_EQ(j["renderer"], "point");
    EXPECT_EQ(j["filter"], true);
    EXPECT_NEAR(j["filter_sigma"].get<double>(), 0.7, 1e-6);
    const lcsn::CompiledTexture tex = lcsn::compile(lcsn::parse_asset(kAsset, "a.lcsn.json"));
    const lcsn::Image f = lcsn::read_image((work_ / "f.exr").string());
    ASSERT_EQ(f.width, 20);
    for (int y = 0; y < 16; y += 5)
        for (int x = 0; x < 20; x += 3) {
            const glm::dvec2 p((x + 0.5) * 0.3, (y + 0.5) * 0.3);
            const float v = lcsn::evaluate_filtered(tex, p, glm::vec2(0.3f, 0.f), glm::vec2(0.f, 0.3f), 0.7f).value;
            EXPECT_EQ(f.pixels[static_cast<size_t>(y * 20 + x)], v) << x << "," << y;
        }
    ASSERT_EQ(r[1].rc, 0) << r[1].err;
    ASSERT_EQ(r[2].rc, 0) << r[2].err;
    {
        lcsn::RenderParams rp;
        rp.width = 12;
        rp.height = 10;
        rp.scale = 0.05;
        rp.tilt_degrees = 40.0;
        rp.supersample = 3;
        rp.threads = 1;
        EXPECT_EQ(lcsn::read_image((work_ / "s.exr").string()).pixels, lcsn::render(tex, rp).pixels);
    }
    const char* bad[][2] = {{"-1", "1"}, {"nan", "1"}, {"inf", "1"}, {"70", "1"}, {"--filter-sigma needs --filter", "2"},
                            {"exclusive", "2"}, {"CPU-only", "2"}};
    for (size_t i = 0; i < 7; ++i) {
        const CmdResult& c = r[3 + i];
        SCOPED_TRACE(i);
        EXPECT_EQ(c.rc, std::stoi(bad[i][1])) << c.err;
        EXPECT_NE(c.err.find(bad[i][0]), std::string::npos) << c.err;
        EXPECT_TRUE(c.out.empty()) << c.out;
    }
    EXPECT_NE(r[3].err.find("--filter-sigma"), std::string::npos) << r[3].err;
    EXPECT_NE(r[6].err.find("--perspective"), std::string::npos) << r[6].err;
    EXPECT_EQ(read_text(work_ / "out.exr"), "previous contents");
    expect_only({"a.lcsn.json", "out.exr", "f.exr", "t.exr", "s.exr"});
}

TEST_F(Cli, Info) {
    const std::vector<CmdResult> r = run_all({"info a.lcsn.json --json", "info a.lcsn.json"});
    ASSERT_EQ(r[0].rc, 0) << r[0].err;
    const nlohmann::json j = parse_line(r[0].out);
    EXPECT_EQ(j["command"], "info");
    EXPECT_EQ(j["name"], "cli-test");
    EXPECT_EQ(j["seed"], 3);
    ASSERT_EQ(j["layers"].size(), 2u);
    const auto& spot = j["layers"][0];
    EXPECT_EQ(spot["index"], 0);
    EXPECT_EQ(spot["type"], "spot");
    EXPECT_EQ(spot["role"], "output");
    EXPECT_EQ(spot["cell_size"], 1);
    EXPECT_EQ(spot["distribution"]["type"], "poisson");
    EXPECT_NEAR(spot["distribution"]["impulses_per_cell"].get<double>(), 4.0, 1e-6);
    EXPECT_EQ(spot["kernels"], 1);
    EXPECT_EQ(spot["gaussians"], 2);
    EXPECT_EQ(spot["gaussians_per_kernel_max"], 2);
    for (const char* k : {"weight", "support_cells", "cells_visited_per_point", "mean", "variance", "exact",
                          "keep_fraction", "gaussian_evals_per_pixel"})
        EXPECT_TRUE(spot.contains(k)) << k;
    const double R = spot["support_cells"].get<double>();
    const int w = static_cast<int>(std::ceil(2 * (R + 1e-4))) + 1;
    EXPECT_EQ(spot["cells_visited_per_point"], w * w);
    EXPECT_GT(spot["variance"].get<double>(), 0.0);
    EXPECT_GT(spot["gaussian_evals_per_pixel"].get<double>(), 0.0);
    EXPECT_EQ(j["layers"][1]["type"], "lrp");
    EXPECT_EQ(j["layers"][1]["weight"], 0.5);
    EXPECT_EQ(j["totals"]["gaussians"], 2);
    EXPECT_EQ(j["totals"]["layers"], 2);

    ASSERT_EQ(r[1].rc, 0) << r[1].err;
    EXPECT_NE(r[1].out.find("cli-test"), std::string::npos);
    EXPECT_NE(r[1].out.find("poisson"), std::string::npos);
}

TEST_F(Cli, UsageErrorsExitTwo) {
    const std::vector<std::string> args = {"frobnicate a.lcsn.json",
                                           "",
                                           "render a.lcsn.json --size 16x16",            // no -o
                                           "render a.lcsn.json -o out.png --size 64",    // bad --size syntax
                                           "render a.lcsn.json -o out.png --channel rgb",
                                           "bench --backend vulkan --size 16x16"};
    const std::vector<CmdResult> r = run_all(args);
    for (size_t i = 0; i < args.size(); ++i) {
        SCOPED_TRACE(args[i]);
        EXPECT_EQ(r[i].rc, 2) << r[i].err;
        EXPECT_NE(r[i].err.find("Usage"), std::string::npos) << r[i].err;
        EXPECT_TRUE(r[i].out.empty()) << r[i].out;
    }
    EXPECT_NE(r[0].err.find("frobnicate"), std::string::npos) << r[0].err;
    EXPECT_NE(r[2].err.find("--output"), std::string::npos) << r[2].err;
    EXPECT_NE(r[3].err.find("--size"), std::string::npos) << r[3].err;
    EXPECT_NE(r[5].err.find("backend vulkan is not built yet"), std::string::npos) << r[5].err;
    expect_only({"a.lcsn.json"});
}

TEST_F(Cli, InputErrorsExitOneAndLeaveNothing) {
    write_text(work_ / "bad.lcsn.json", kBadAsset);
    write_text(work_ / "trunc.lcsn.json", std::string(kAsset).substr(0, 120));
    write_text(work_ / "out.png", "previous contents");  // must survive every failed render
    // 100000 levels of nesting used to overflow the stack (SIGSEGV): the loader stops at 64 (issue 12).
    write_text(work_ / "deep.lcsn.json", std::string(100000, '[') + std::string(100000, ']'));
    struct Case {
        std::string args;
        std::vector<std::string> err;  // each must appear on stderr
    };
    const std::vector<Case> cases = {
        {"render bad.lcsn.json -o out.png", {"bad.lcsn.json", "sigma", "-2"}},
        {"render trunc.lcsn.json -o out.png", {"trunc.lcsn.json"}},
        {"render a.lcsn.json -o out.png --size 0x10", {"0x10"}},
        {"render a.lcsn.json -o no/such/folder/x.png", {"no/such/folder/x.png"}},
        {"render a.lcsn.json -o x.jpg", {".jpg", ".png", ".exr"}},
        {"info bad.lcsn.json", {"bad.lcsn.json", "sigma"}},
        {"render deep.lcsn.json -o out.png", {"deep.lcsn.json: [0][0]", "nested deeper than 64 levels"}},
        {"info deep.lcsn.json", {"deep.lcsn.json: [0][0]", "nested deeper than 64 levels"}},
    };
    std::vector<std::string> args;
    for (const Case& c : cases) args.push_back(c.args);
    const std::vector<CmdResult> r = run_all(args);
    for (size_t i = 0; i < cases.size(); ++i) {
        SCOPED_TRACE(cases[i].args);
        EXPECT_EQ(r[i].rc, 1) << r[i].err;
        for (const std::string& s : cases[i].err)
            EXPECT_NE(r[i].err.find(s), std::string::npos) << s << " in: " << r[i].err;
        EXPECT_TRUE(r[i].out.empty()) << r[i].out;
    }
    EXPECT_EQ(read_text(work_ / "out.png"), "previous contents");
    expect_only({"a.lcsn.json", "bad.lcsn.json", "trunc.lcsn.json", "deep.lcsn.json", "out.png"});
    // A successful render replaces it.
    ASSERT_EQ(run("render a.lcsn.json -o out.png --size 8x8").rc, 0);
    EXPECT_EQ(lcsn::read_image((work_ / "out.png").string()).width, 8);
    expect_only({"a.lcsn.json", "bad.lcsn.json", "trunc.lcsn.json", "deep.lcsn.json", "out.png"});
}

// `lcsn bench --filter --footprints LIST`: one line per configuration and listed footprint, in the
// listed order; a bad list or --footprints without --filter is a usage error naming the option.
TEST_F(Cli, BenchFilterFootprints) {
    const std::vector<CmdResult> r = run_all({"bench --backend cpu --filter --json --size 8x8 --repeat 1 --footprints 0.5,2",
                                              "bench --backend cpu --filter --size 8x8 --footprints 0,1",
                                              "bench --backend cpu --filter --size 8x8 --footprints 1,abc",
                                              "bench --backend cpu --size 8x8 --footprints 1"});
    ASSERT_EQ(r[0].rc, 0) << r[0].err;
    std::istringstream lines(r[0].out);
    std::string line;
    std::vector<double> seen;
    while (std::getline(lines, line)) {
        const nlohmann::json j = nlohmann::json::parse(line);
        EXPECT_EQ(j["mode"], "filter");
        seen.push_back(j["footprint_cells"].get<double>());
        EXPECT_GT(j["filtered_seconds"].get<double>(), 0.0);
    }
    ASSERT_FALSE(seen.empty());
    ASSERT_EQ(seen.size() % 2, 0u);
    for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i % 2 == 0 ? 0.5 : 2.0) << i;
    for (size_t i = 1; i < r.size(); ++i) {
        EXPECT_EQ(r[i].rc, 2) << r[i].err;
        EXPECT_NE(r[i].err.find("--footprints"), std::string::npos) << r[i].err;
        EXPECT_TRUE(r[i].out.empty()) << r[i].out;
    }
    EXPECT_NE(r[1].err.find("Value 0 not in range"), std::string::npos) << r[1].err;
    EXPECT_NE(r[2].err.find("abc"), std::string::npos) << r[2].err;
    EXPECT_NE(r[3].err.find("applies to --filter only"), std::string::npos) << r[3].err;
}

TEST_F(Cli, BenchJson) {
    const CmdResult r = run("bench --backend cpu --json --size 128x128 --repeat 1");
    ASSERT_EQ(r.rc, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    int n = 0, point = 0;
    std::set<std::pair<int, std::string>> splat;
    while (std::getline(lines, line)) {
        SCOPED_TRACE(line);
        const nlohmann::json j = nlohmann::json::parse(line);
        for (const char* k : {"backend", "renderer", "gaussians", "distribution", "impulses_per_cell", "mpix_per_s",
                              "gaussian_evals_per_pixel", "seconds", "threads", "width", "height"})
            EXPECT_TRUE(j.contains(k)) << k;
        EXPECT_EQ(j["backend"], "cpu");
        EXPECT_EQ(j["width"], 128);
        EXPECT_EQ(j["height"], 128);
        EXPECT_GT(j["mpix_per_s"].get<double>(), 0.0);
        const std::string dist = j["distribution"];
        EXPECT_TRUE(dist == "jittered" || dist == "poisson");
        EXPECT_EQ(j["impulses_per_cell"].get<double>(), dist == "jittered" ? 1.0 : 8.0);
        // Measured evaluations agree with the closed-form expectation (128x128 pixels hold 16 cells).
        const double measured = j["gaussian_evals_per_pixel"], expected = j["expected_gaussian_evals_per_pixel"];
        EXPECT_NEAR(measured, expected, 0.5 * expected);
        if (j["renderer"] == "point") {
            ++point;
            EXPECT_EQ(j["gaussians"], 8);
            EXPECT_EQ(dist, "jittered");
        } else {
            EXPECT_EQ(j["renderer"], "splat");
            splat.insert({j["gaussians"].get<int>(), dist});
        }
        ++n;
    }
    EXPECT_EQ(n, 9);
    EXPECT_EQ(point, 1);
    EXPECT_EQ(splat.size(), 8u);
    for (int g : {1, 4, 8, 20})
        for (const char* d : {"jittered", "poisson"}) EXPECT_EQ(splat.count({g, d}), 1u) << g << " " << d;
}

TEST_F(Cli, VersionAndHelp) {
    const std::vector<CmdResult> r = run_all({"--version", "help render", "--help"});
    EXPECT_EQ(r[0].rc, 0);
    EXPECT_EQ(r[0].out.rfind("lcsn ", 0), 0u) << r[0].out;
    EXPECT_EQ(r[1].rc, 0);
    EXPECT_NE(r[1].out.find("--reference"), std::string::npos) << r[1].out;
    EXPECT_EQ(r[2].rc, 0);
    for (const char* s : {"render", "info", "bench"}) EXPECT_NE(r[2].out.find(s), std::string::npos) << s;
    expect_only({"a.lcsn.json"});
}
