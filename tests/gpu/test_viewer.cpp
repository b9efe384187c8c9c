// `lcsn-view` under Xvfb: `--screenshot OUT.png --frames N` renders N frames in a GLFW window (an EGL
// context on the X server), reads the window back and exits; the screenshot must match the CPU
// reference render of the same view (`lcsn render --backend cpu`, 8-bit PNG).
// Tolerance: every channel within 2/255 of the reference, except an allowance of at most 0.1% of the
// channel values, which may differ by up to 8/255 (the GL and CPU values differ by up to 1e-4 of the
// range, which can move a value across an 8-bit rounding boundary; 2/255 already covers that, the
// allowance is for values at a clamp edge where the display path rounds on the GPU). The same holds
// for the filtered program after the F key against `lcsn render --backend cpu --filter`.
// Needs xvfb-run (Debian: xvfb, xauth) and libglfw3: a missing one fails the test. Runs under
// tests/common/hermetic.sh (a temporary HOME and XDG folders).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "lcsn/image_io.hpp"
#include "lcsn/render.hpp"

namespace fs = std::filesystem;

namespace {

int sh(const std::string& cmd, std::string* log) {
    const fs::path out = fs::temp_directory_path() / ("lcsn_viewer_log_" + std::to_string(::getpid()) + ".txt");
    const int st = std::system((cmd + " > '" + out.string() + "' 2>&1").c_str());
    std::ifstream in(out);
    std::ostringstream s;
    s << in.rdbuf();
    if (log) *log = s.str();
    fs::remove(out);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Per-channel comparison of a screenshot (3 channels) with a reference render (1 or 3): the largest
// difference and how many values differ by more than 2/255, both in 1/255.
struct Diff {
    double worst = 0.0;
    size_t over = 0, total = 0;
};
Diff diff(const lcsn::Image& shot, const lcsn::Image& ref) {
    Diff d;
    for (int y = 0; y < shot.height; ++y)
        for (int x = 0; x < shot.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = size_t(y) * shot.width + x;
                const double s = shot.pixels[i * 3 + c];
                const double r = ref.pixels[i * ref.channels + (ref.channels == 1 ? 0 : c)];
                const double e = std::abs(s - r) * 255.0;
                d.worst = std::max(d.worst, e);
                d.over += e > 2.0 + 1e-3;
                ++d.total;
            }
    return d;
}

// `keys`: lcsn-view's --keys (pressed one per frame from the second); `render_extra`: options of the
// reference render only (--filter when the keys switch the viewer to the filtered program); with
// `unlike`, the reference render without render_extra must differ clearly from the screenshot.
void compare_view(const std::string& asset, const std::string& channel, const std::string& scale = "0.02",
                  const std::string& keys = "", const std::string& render_extra = "", bool unlike = false) {
    SCOPED_TRACE(asset + " " + channel + " " + keys);
    const fs::path dir = fs::temp_directory_path() / ("lcsn_viewer_" + std::to_string(::getpid()) + "_" + channel + keys);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string a = std::string(LCSN_SOURCE_DIR) + "/examples/" + asset;
    const std::string view = "--size 160x120 --origin=1.5,0.25 --scale " + scale + " --channel " + channel;
    std::string log;
    ASSERT_EQ(sh("command -v xvfb-run", &log), 0) << "xvfb-run not found (Debian: apt-get install xvfb xauth)";
    // Its own HOME and XDG folders (tests/common/hermetic.sh): nothing of the user's is read or written.
    const int rc = sh("cd '" + dir.string() + "' && sh '" LCSN_SOURCE_DIR "/tests/common/hermetic.sh' timeout 300 xvfb-run -a -s '-screen 0 640x480x24' '" LCSN_VIEW "' '" + a +
                          "' " + view + " --screenshot shot.png --frames 3" + (keys.empty() ? "" : " --keys " + keys),
                      &log);
    ASSERT_EQ(rc, 0) << log;
    ASSERT_NE(log.find("wrote shot.png"), std::string::npos) << log;
    if (keys.find('F') != std::string::npos)
        EXPECT_NE(log.find("lcsn-view: filtered (anti-aliased)"), std::string::npos) << log;
    ASSERT_EQ(sh("cd '" + dir.string() + "' && '" LCSN_CLI "' render '" + a + "' -o ref.png --backend cpu " + view + " " + render_extra, &log), 0)
        << log;
    const lcsn::Image shot = lcsn::read_image((dir / "shot.png").string());
    const lcsn::Image ref = lcsn::read_image((dir / "ref.png").string());
    ASSERT_EQ(shot.width, 160);
    ASSERT_EQ(shot.height, 120);
    ASSERT_EQ(ref.width, shot.width);
    ASSERT_EQ(ref.height, shot.height);
    ASSERT_EQ(shot.channels, 3);
    ASSERT_TRUE(ref.channels == 1 || ref.channels == 3) << ref.channels;
    const Diff d = diff(shot, ref);
    std::printf("[ viewer ] %s %s%s: max |screenshot - reference%s| %.1f/255, %zu of %zu values over 2/255\n", asset.c_str(),
                channel.c_str(), keys.empty() ? "" : (", keys " + keys).c_str(), render_extra.empty() ? "" : (" " + render_extra).c_str(),
                d.worst, d.over, d.total);
    EXPECT_LE(d.worst, 8.0 + 1e-3);
    EXPECT_LE(double(d.over), 0.001 * double(d.total));
    if (unlike) {
        // The image changed: the render without render_extra (the program before the keys) differs
        // by more than 2/255 in at least a quarter of the values.
        ASSERT_EQ(sh("cd '" + dir.string() + "' && '" LCSN_CLI "' render '" + a + "' -o before.png --backend cpu " + view, &log), 0) << log;
        const Diff u = diff(shot, lcsn::read_image((dir / "before.png").string()));
        std::printf("[ viewer ] %s: against the render without %s: max %.1f/255, %zu of %zu values over 2/255\n", asset.c_str(),
                    render_extra.c_str(), u.worst, u.over, u.total);
        EXPECT_GE(double(u.over), 0.25 * double(u.total)) << "the keys " << keys << " did not change the image";
    }
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(Viewer, ScreenshotMatchesCpuReferenceValue) { compare_view("fig2a-two-gaussian-spot.lcsn.json", "value"); }

TEST(Viewer, ScreenshotMatchesCpuReferenceNormal) { compare_view("fig3a-irregular.lcsn.json", "normal"); }

// The F key (pressed through the viewer's key callback, --keys F, after an unfiltered first frame)
// switches to the filtered program: the screenshot matches `lcsn render --backend cpu --filter` and
// differs from the unfiltered render. One texture unit per pixel: the footprint spans a cell.
TEST(Viewer, FKeySwitchesToTheFilteredProgram) {
    compare_view("fig2a-two-gaussian-spot.lcsn.json", "value", "1", "F", "--filter", true);
}

}  // namespace
