#include "firetrack/sim/scene_renderer.hpp"

#include <gtest/gtest.h>

TEST(SceneRenderer, Placeholder) { SUCCEED(); }
