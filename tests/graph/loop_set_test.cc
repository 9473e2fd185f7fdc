#include "constraint/graph/loop_set.h"

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/graph/constraint_graph.h"
#include "constraint/model/assembly.h"

namespace constraint {
namespace {

struct BodySpec {
  std::string name;
  bool fixed = false;
};
struct JointSpec {
  std::string name, a, b;
  JointType type = JointType::kRevolute;
};

Assembly Build(const std::vector<BodySpec>& bodies, const std::vector<JointSpec>& joints) {
  AssemblyBuilder builder;
  for (const BodySpec& b : bodies) builder.AddBody({b.name, b.fixed});
  for (const JointSpec& s : joints) {
    Joint j;
    j.name = s.name;
    j.type = s.type;
    j.body_a = s.a;
    j.body_b = s.b;
    builder.AddJoint(j);
  }
  StatusOr<Assembly> built = builder.Build();
  EXPECT_TRUE(built.ok()) << built.status().message();
  return std::move(built).value();
}

// The test's own notion of a graph vertex: every fixed body is the ground (-1).
int Vertex(const Assembly& assembly, int body) {
  return assembly.bodies()[body].fixed ? -1 : body;
}

// Index of a body by name, without the code under test.
int BodyIndex(const Assembly& assembly, const std::string& name) {
  for (size_t i = 0; i < assembly.bodies().size(); ++i) {
    if (assembly.bodies()[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no body " << name;
  return -1;
}

// The bodies a step leaves and enters, from the joint's body_a/body_b and direction.
std::pair<int, int> StepBodies(const Assembly& assembly, const JointStep& s) {
  const Joint& j = assembly.joints()[s.joint];
  const int a = BodyIndex(assembly, j.body_a), b = BodyIndex(assembly, j.body_b);
  return s.forward ? std::pair{a, b} : std::pair{b, a};
}

// A loop is a closed walk: each step starts where the previous one ended, the last ends
// where the first started, and no joint is used twice.
void ExpectClosed(const Assembly& assembly, const Loop& loop) {
  ASSERT_FALSE(loop.steps.empty());
  std::set<int> joints;
  for (size_t i = 0; i < loop.steps.size(); ++i) {
    const JointStep& s = loop.steps[i];
    ASSERT_GE(s.joint, 0);
    ASSERT_LT(s.joint, static_cast<int>(assembly.joints().size()));
    EXPECT_TRUE(joints.insert(s.joint).second) << "joint " << s.joint << " used twice";
    const JointStep& next = loop.steps[(i + 1) % loop.steps.size()];
    EXPECT_EQ(Vertex(assembly, StepBodies(assembly, s).second),
              Vertex(assembly, StepBodies(assembly, next).first))
        << "step " << i << " (joint " << assembly.joints()[s.joint].name << ") does not lead to step "
        << (i + 1) % loop.steps.size();
  }
}

// A body's tree path walks from its root (the ground, or the part's root body) to it.
void ExpectPath(const Assembly& assembly, const LoopSet& set, int body) {
  const std::vector<JointStep> path = set.PathTo(body);
  int at = Vertex(assembly, set.root[body]);
  if (!set.floating[body]) {
    EXPECT_EQ(at, -1) << assembly.bodies()[body].name;
  }
  for (const JointStep& s : path) {
    const auto [from, to] = StepBodies(assembly, s);
    EXPECT_EQ(Vertex(assembly, from), at) << assembly.bodies()[body].name;
    at = Vertex(assembly, to);
  }
  EXPECT_EQ(at, Vertex(assembly, body)) << assembly.bodies()[body].name;
}

std::vector<int> SortedJoints(const Loop& loop) {
  std::vector<int> joints;
  for (const JointStep& s : loop.steps) joints.push_back(s.joint);
  std::sort(joints.begin(), joints.end());
  return joints;
}

void ExpectConsistent(const Assembly& assembly, const LoopSet& set) {
  ASSERT_EQ(set.tree_step.size(), assembly.bodies().size());
  ASSERT_EQ(set.root.size(), assembly.bodies().size());
  ASSERT_EQ(set.floating.size(), assembly.bodies().size());
  ASSERT_EQ(set.in_loop.size(), assembly.joints().size());
  ASSERT_LE(set.independent, static_cast<int>(set.loops.size()));
  for (const Loop& loop : set.loops) ExpectClosed(assembly, loop);
  for (size_t b = 0; b < assembly.bodies().size(); ++b) ExpectPath(assembly, set, static_cast<int>(b));
  std::vector<bool> in_loop(assembly.joints().size(), false);
  for (int i = 0; i < set.independent; ++i) {
    EXPECT_FALSE(set.loops[i].redundant);
    for (const JointStep& s : set.loops[i].steps) in_loop[s.joint] = true;
  }
  for (size_t i = set.independent; i < set.loops.size(); ++i) EXPECT_TRUE(set.loops[i].redundant);
  EXPECT_EQ(set.in_loop, in_loop);
  // Independence: each independent loop has a joint of its own (its chord).
  for (int i = 0; i < set.independent; ++i) {
    bool own = false;
    for (const JointStep& s : set.loops[i].steps) {
      bool elsewhere = false;
      for (int k = 0; k < set.independent; ++k) {
        if (k == i) continue;
        for (const JointStep& t : set.loops[k].steps) elsewhere |= t.joint == s.joint;
      }
      own |= !elsewhere;
    }
    EXPECT_TRUE(own) << "loop " << i << " has no joint of its own";
  }
}

LoopSet Loops(const Assembly& assembly, bool redundant = false) {
  const ConstraintGraph graph(assembly);
  LoopSet set = FindLoops(assembly, graph, {.redundant_loops = redundant});
  ExpectConsistent(assembly, set);
  return set;
}

Assembly FourBar() {
  // C runs against the direction of the loop (body_a = rocker).
  return Build({{"ground", true}, {"crank"}, {"coupler"}, {"rocker"}},
               {{"A", "ground", "crank"},
                {"B", "crank", "coupler"},
                {"C", "rocker", "coupler"},
                {"D", "ground", "rocker"}});
}

TEST(LoopSetTest, FourBarHasOneLoopOfFourSteps) {
  const Assembly assembly = FourBar();
  const ConstraintGraph graph(assembly);
  EXPECT_EQ(graph.num_vertices(), 4);
  EXPECT_EQ(graph.num_edges(), 4);
  EXPECT_EQ(graph.num_components(), 1);
  ASSERT_TRUE(graph.ground().has_value());
  EXPECT_EQ(graph.VertexOf(0), *graph.ground());
  const LoopSet set = Loops(assembly);
  ASSERT_EQ(set.loops.size(), 1u);
  EXPECT_EQ(set.independent, 1);
  EXPECT_EQ(set.parts, 1);
  EXPECT_EQ(set.loops[0].steps.size(), 4u);
  EXPECT_EQ(SortedJoints(set.loops[0]), (std::vector<int>{0, 1, 2, 3}));
  for (bool b : set.in_loop) EXPECT_TRUE(b);
  for (size_t b = 0; b < 4; ++b) {
    EXPECT_FALSE(set.floating[b]);
    EXPECT_EQ(set.root[b], 0);
  }
  EXPECT_TRUE(set.PathTo(0).empty());
  // Breadth first from the ground: crank and rocker are one joint away, the coupler two.
  EXPECT_EQ(set.PathTo(1).size(), 1u);
  EXPECT_EQ(set.PathTo(3).size(), 1u);
  EXPECT_EQ(set.PathTo(2).size(), 2u);
  // Both directions occur: a loop around the four-bar runs against A or D, and C
  // (defined rocker → coupler) against the other two.
  int backward = 0;
  for (const JointStep& s : set.loops[0].steps) backward += !s.forward;
  EXPECT_GT(backward, 0);
  EXPECT_LT(backward, 4);
  // Redundant loops: nothing to compose.
  EXPECT_EQ(Loops(assembly, true).loops.size(), 1u);
}

Assembly ThreeLegs() {
  // Three two-joint legs from the ground to the platform; the middle leg's joints are
  // defined against the direction ground → platform.
  return Build({{"ground", true}, {"platform"}, {"leg1"}, {"leg2"}, {"leg3"}},
               {{"a1", "ground", "leg1"},
                {"b1", "leg1", "platform"},
                {"a2", "leg2", "ground"},
                {"b2", "platform", "leg2"},
                {"a3", "ground", "leg3"},
                {"b3", "leg3", "platform"}});
}

TEST(LoopSetTest, ThreeLegsHaveTwoIndependentLoops) {
  const Assembly assembly = ThreeLegs();
  const LoopSet set = Loops(assembly);
  EXPECT_EQ(set.independent, 2);
  ASSERT_EQ(set.loops.size(), 2u);
  for (const Loop& loop : set.loops) EXPECT_EQ(loop.steps.size(), 4u);
  EXPECT_NE(SortedJoints(set.loops[0]), SortedJoints(set.loops[1]));
  for (bool b : set.in_loop) EXPECT_TRUE(b);
  EXPECT_EQ(set.PathTo(1).size(), 2u);  // the platform is two joints from the ground
}

TEST(LoopSetTest, RedundantLoopsAddTheComposedLoop) {
  const Assembly assembly = ThreeLegs();
  const LoopSet set = Loops(assembly, true);
  EXPECT_EQ(set.independent, 2);
  ASSERT_EQ(set.loops.size(), 3u);
  EXPECT_TRUE(set.loops[2].redundant);
  // The composition of the two fundamental loops: their symmetric difference.
  std::vector<int> a = SortedJoints(set.loops[0]), b = SortedJoints(set.loops[1]), expected;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(expected));
  EXPECT_EQ(SortedJoints(set.loops[2]), expected);
  EXPECT_EQ(set.loops[2].steps.size(), 4u);
  // Together the three loops use every leg in exactly two loops.
  std::vector<int> uses(assembly.joints().size(), 0);
  for (const Loop& loop : set.loops) {
    for (const JointStep& s : loop.steps) ++uses[s.joint];
  }
  for (int u : uses) EXPECT_EQ(u, 2);
}

TEST(LoopSetTest, LoopsThatShareNoJointAreNotComposed) {
  // Two four-bars on the same ground, sharing no joint.
  const Assembly assembly = Build(
      {{"ground", true}, {"c1"}, {"k1"}, {"r1"}, {"c2"}, {"k2"}, {"r2"}},
      {{"A1", "ground", "c1"}, {"B1", "c1", "k1"}, {"C1", "k1", "r1"}, {"D1", "r1", "ground"},
       {"A2", "ground", "c2"}, {"B2", "c2", "k2"}, {"C2", "k2", "r2"}, {"D2", "r2", "ground"}});
  const LoopSet set = Loops(assembly, true);
  EXPECT_EQ(set.independent, 2);
  EXPECT_EQ(set.loops.size(), 2u);
}

TEST(LoopSetTest, PendantBodyHasATreePathButNoLoop) {
  const Assembly assembly =
      Build({{"ground", true}, {"crank"}, {"coupler"}, {"rocker"}, {"arm"}, {"hand"}},
            {{"A", "ground", "crank"},
             {"B", "crank", "coupler"},
             {"C", "rocker", "coupler"},
             {"D", "ground", "rocker"},
             {"E", "arm", "coupler"},  // against the tree direction
             {"F", "arm", "hand"}});
  const LoopSet set = Loops(assembly);
  EXPECT_EQ(set.independent, 1);
  EXPECT_EQ(set.loops[0].steps.size(), 4u);
  EXPECT_FALSE(set.in_loop[4]);
  EXPECT_FALSE(set.in_loop[5]);
  for (int j = 0; j < 4; ++j) EXPECT_TRUE(set.in_loop[j]);
  EXPECT_FALSE(set.floating[4]);
  EXPECT_FALSE(set.floating[5]);
  ASSERT_EQ(set.PathTo(4).size(), 3u);
  EXPECT_EQ(set.PathTo(4).back(), (JointStep{4, false}));
  ASSERT_EQ(set.PathTo(5).size(), 4u);
  EXPECT_EQ(set.PathTo(5).back(), (JointStep{5, true}));
  EXPECT_EQ(set.root[5], 0);
}

TEST(LoopSetTest, UnjoinedBodiesAndUngroundedPartsFloat) {
  const Assembly assembly =
      Build({{"ground", true}, {"crank"}, {"loose"}, {"a"}, {"b"}, {"c"}},
            {{"A", "ground", "crank"}, {"ab", "a", "b"}, {"cb", "c", "b"}});
  const ConstraintGraph graph(assembly);
  EXPECT_EQ(graph.num_components(), 3);
  EXPECT_EQ(graph.component()[graph.VertexOf(0)], 0);  // the ground's part is part 0
  const LoopSet set = Loops(assembly);
  EXPECT_EQ(set.parts, 3);
  EXPECT_EQ(set.independent, 0);
  EXPECT_TRUE(set.loops.empty());
  EXPECT_FALSE(set.floating[0]);
  EXPECT_FALSE(set.floating[1]);
  EXPECT_TRUE(set.floating[2]);
  EXPECT_EQ(set.root[2], 2);
  EXPECT_TRUE(set.PathTo(2).empty());
  for (int body : {3, 4, 5}) {
    EXPECT_TRUE(set.floating[body]);
    EXPECT_EQ(set.root[body], 3);  // the part's first body
  }
  EXPECT_EQ(set.PathTo(4), (std::vector<JointStep>{{1, true}}));
  EXPECT_EQ(set.PathTo(5), (std::vector<JointStep>{{1, true}, {2, false}}));
  for (bool b : set.in_loop) EXPECT_FALSE(b);
}

TEST(LoopSetTest, WithoutFixedBodiesEverythingFloats) {
  const Assembly assembly =
      Build({{"a"}, {"b"}, {"c"}}, {{"ab", "a", "b"}, {"bc", "b", "c"}, {"ca", "c", "a"}});
  const ConstraintGraph graph(assembly);
  EXPECT_FALSE(graph.ground().has_value());
  const LoopSet set = Loops(assembly);
  EXPECT_EQ(set.independent, 1);
  EXPECT_EQ(set.loops[0].steps.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_TRUE(set.floating[b]);
    EXPECT_EQ(set.root[b], 0);
  }
}

TEST(LoopSetTest, FixedBodiesAreOneGround) {
  const Assembly assembly =
      Build({{"base", true}, {"arm"}, {"table", true}},
            {{"bolt", "base", "table", JointType::kFixed},
             {"pin", "base", "arm"},
             {"rest", "arm", "table"}});
  const ConstraintGraph graph(assembly);
  EXPECT_EQ(graph.num_vertices(), 2);
  EXPECT_EQ(graph.VertexOf(0), graph.VertexOf(2));
  EXPECT_EQ(graph.Ends(0), std::pair(*graph.ground(), *graph.ground()));
  const LoopSet set = Loops(assembly);
  EXPECT_EQ(set.parts, 1);
  EXPECT_EQ(set.independent, 2);
  ASSERT_EQ(set.loops.size(), 2u);
  std::vector<size_t> sizes = {set.loops[0].steps.size(), set.loops[1].steps.size()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<size_t>{1, 2}));
  for (const Loop& loop : set.loops) {
    if (loop.steps.size() == 1) {
      EXPECT_EQ(loop.steps[0].joint, 0);
    }
  }
  EXPECT_TRUE(set.PathTo(0).empty());
  EXPECT_TRUE(set.PathTo(2).empty());
  EXPECT_FALSE(set.floating[2]);
}

TEST(LoopSetTest, RandomGraphsHaveTheCyclomaticNumberOfLoops) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 9)(rng);
    const int m = std::uniform_int_distribution<int>(0, 14)(rng);
    std::vector<BodySpec> bodies;
    for (int i = 0; i < n; ++i) {
      bodies.push_back({"b" + std::to_string(i), std::bernoulli_distribution(0.25)(rng)});
    }
    std::vector<JointSpec> joints;
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int k = 0; k < m; ++k) {
      int a = pick(rng), b = pick(rng);
      if (a == b) continue;
      joints.push_back({"j" + std::to_string(k), bodies[a].name, bodies[b].name});
    }
    const Assembly assembly = Build(bodies, joints);
    // The test's own count: vertices with the fixed bodies merged, parts by union-find.
    std::vector<int> parent(n + 1);
    for (int i = 0; i <= n; ++i) parent[i] = i;
    auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    auto vertex = [&](int body) { return assembly.bodies()[body].fixed ? n : body; };
    std::set<int> vertices;
    for (int b = 0; b < n; ++b) vertices.insert(vertex(b));
    for (size_t j = 0; j < assembly.joints().size(); ++j) {
      parent[find(vertex(assembly.BodyA(static_cast<int>(j))))] =
          find(vertex(assembly.BodyB(static_cast<int>(j))));
    }
    std::set<int> parts;
    for (int v : vertices) parts.insert(find(v));
    const int cyclomatic = static_cast<int>(assembly.joints().size()) -
                           static_cast<int>(vertices.size()) + static_cast<int>(parts.size());
    SCOPED_TRACE("trial " + std::to_string(trial));
    const LoopSet set = Loops(assembly, trial % 2 == 1);
    EXPECT_EQ(set.independent, cyclomatic);
    EXPECT_EQ(set.parts, static_cast<int>(parts.size()));
    for (int b = 0; b < n; ++b) {
      const bool grounded = std::any_of(vertices.begin(), vertices.end(), [&](int v) {
        return v == n && find(v) == find(vertex(b));
      });
      EXPECT_EQ(set.floating[b], !grounded) << "body " << b;
    }
  }
}

}  // namespace
}  // namespace constraint
