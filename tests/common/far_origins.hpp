// Origins (texture units) far apart, for judging a fit over other realisations of its synthesis: the
// cells, and so the impulses, under each are unrelated to the others' and to the origin's. They differ
// from lcsn::fit::path_choice_origins(), so a test does not re-measure the syntheses the fit chose by.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

namespace lcsn::test {

inline std::vector<glm::dvec2> far_origins(int count) {
    std::vector<glm::dvec2> origins;
    for (int i = 1; i <= count; ++i) origins.emplace_back(4096.0 * i, 2731.0 * i);
    return origins;
}

}  // namespace lcsn::test
