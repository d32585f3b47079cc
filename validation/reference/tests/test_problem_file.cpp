// The problem file: the Kasama scene reads as the scene document says, overrides apply, and
// bad input names its key.
#include "seep/reference/problem_file.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace seep::reference;

namespace {

const std::string kasama_path = std::string(SEEP_REFERENCE_SCENES) + "/kasama_reference.toml";

const std::string minimal = R"(
[material]
porosity = 0.4
d50 = 0.02
[geometry]
vertices = [[0, 0], [1, 0], [1, 1], [0, 1]]
[[geometry.edges]]
segments = [{ type = "no_flow", name = "bottom" }]
[[geometry.edges]]
segments = [{ type = "head", head = 0.0, name = "right" }]
[[geometry.edges]]
segments = [{ type = "no_flow", name = "top" }]
[[geometry.edges]]
segments = [{ type = "head", head = 0.1, name = "left" }]
[grids]
spacings = [0.2, 0.1, 0.05]
)";

std::string error_of(const std::string& text) {
  try {
    parse_problem(text, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(ProblemFile, KasamaSceneMatchesTheSceneDocument) {
  const ProblemFile f = load_problem_file(kasama_path, {{{"sea", 0.040}}, {}});
  const SeepageProblem& p = f.problem;
  ASSERT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.vertices[0], Point(0.90, 0.0));
  EXPECT_EQ(p.vertices[2], Point(1.80, 0.15));
  EXPECT_EQ(p.material.alpha_c, 100.0);
  EXPECT_EQ(p.material.beta_c, 1.1);
  EXPECT_NEAR(critical_gradient(*p.material.specific_gravity, p.material.porosity), 0.5665, 5e-5);
  ASSERT_EQ(p.query_points.size(), 25u);
  // Gauge (c, r) is G(5c + r + 1).
  EXPECT_EQ(p.query_points[0].name, "G1");
  EXPECT_EQ(p.query_points[0].position, Point(1.10, 0.01));
  EXPECT_EQ(p.query_points[6].name, "G7");
  EXPECT_EQ(p.query_points[6].position, Point(1.30, 0.03));
  EXPECT_EQ(p.query_points[24].name, "G25");
  EXPECT_EQ(p.query_points[24].position, Point(1.90, 0.09));
  // The crest: harbour head for x > 1.70, no flow under the caisson, sea head for x < 1.30.
  const PolygonEdge& crest = p.edges[2];
  ASSERT_EQ(crest.segments.size(), 3u);
  EXPECT_EQ(crest.segments[0].head({1.75, 0.15}), 0.0);
  EXPECT_EQ(crest.segments[1].type, BoundaryType::no_flow);
  EXPECT_EQ(crest.segments[2].head({1.25, 0.15}), 0.040);
  EXPECT_EQ(p.edges[3].segments[0].head({1.0, 0.05}), 0.040);
  EXPECT_EQ(f.study.spacings.size(), 5u);
  EXPECT_EQ(f.study.solver.method, NonlinearMethod::newton);
}

TEST(ProblemFile, MinimalFileAndOverrides) {
  const ProblemFile f = parse_problem(minimal, "minimal.toml", {{{"left", 0.2}}, {0.5, 0.25}});
  EXPECT_EQ(f.problem.name, "seepage");
  EXPECT_EQ(f.problem.edges[3].segments[0].head({0, 0.5}), 0.2);
  EXPECT_EQ(f.study.spacings, (std::vector<double>{0.5, 0.25}));
  EXPECT_THROW(parse_problem(minimal, "minimal.toml", {{{"nowhere", 0.2}}, {}}), InputError);
}

TEST(ProblemFile, BadInputNamesTheKey) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string text = minimal;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  EXPECT_NE(error_of(with("d50 = 0.02", "d50 = 0.02\nd5O = 1")).find("material.d5O"),
            std::string::npos);
  EXPECT_NE(error_of(with("porosity = 0.4", "porosity = 1.4")).find("porosity"), std::string::npos);
  EXPECT_NE(error_of(with("[material]", "[material]\nlaw = \"darcy\"")).find("material.law"),
            std::string::npos);
  EXPECT_NE(error_of(with("[material]", "[material]\nalpha_c = 3")).find("custom"),
            std::string::npos);
  EXPECT_NE(error_of(with("\"no_flow\", name = \"top\"", "\"noflow\", name = \"top\""))
                .find("geometry.edges[2].segments[0].type"),
            std::string::npos);
  EXPECT_NE(error_of(with("head = 0.0, ", "")).find("geometry.edges[1].segments[0].head"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          with("[[geometry.edges]]\nsegments = [{ type = \"no_flow\", name = \"top\" }]\n", ""))
          .find("3 edges given for 4 vertices"),
      std::string::npos);
  EXPECT_NE(error_of("[material\n").find("test.toml:"), std::string::npos);
}
