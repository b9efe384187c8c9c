// Textures of the parity tests: the example assets, and targeted textures that each exercise one
// feature of the model (distributions, density sources, kernel selection, LRP, tiling, density layers).
#pragma once

#include <string>
#include <vector>

#include "lcsn/compiled.hpp"
#include "lcsn/model.hpp"

namespace lcsn::gputest {

struct TestTexture {
    std::string name;
    Texture model;
    CompiledTexture compiled;
    double step = 0.1;       // texture units per pixel of the test grid (covers ~6 cells of the coarsest lattice)
};

// examples/*.lcsn.json, loaded with lcsn::load_asset (sorted by file name).
std::vector<TestTexture> example_textures();
// The targeted textures, built in code and validated with lcsn::validate.
std::vector<TestTexture> targeted_textures();
// Textures that some driver is known to miscompute (see test_driver_issues.cpp): two output
// layers that both read density layers (Mesa llvmpipe 22.3 mis-executes the second one).
std::vector<TestTexture> driver_issue_textures();
// Examples and targeted textures.
std::vector<TestTexture> all_textures();

// Compiles a model and picks its grid step.
TestTexture make_test_texture(const std::string& name, const Texture& model);

}  // namespace lcsn::gputest
