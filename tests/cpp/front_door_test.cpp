// The front door: this test is built against the core's public headers only (it links
// clutter::core, not clutter::internal), so it stops compiling when clutter/clutter.h, or a
// header it includes, reaches one of native/src/'s.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "clutter/clutter.h"
#include "scenes.h"

namespace clutter {
namespace {

TEST(FrontDoor, AnalysesAndPlacesThroughClutterHAlone) {
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  TagSet tags;
  tags.defaultTag.composition = {{"books", 0.5}, {"papers", 0.4}, {"pens", 0.1}};
  JobSettings settings;
  settings.count = 4;
  settings.analysis.seed = 1;
  std::vector<std::string> warnings;
  const SceneAnalysis analysis = analyseForClutter(scene, tags, &lib, settings.analysis, warnings);
  EXPECT_FALSE(analysis.regions.empty());
  const JobResult result = placeClutter(scene, lib, tags, settings);
  EXPECT_FALSE(result.placed.empty());
}

}  // namespace
}  // namespace clutter
