#include "ompl_baseline.hpp"

#include "pushgrasp/core/grid.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/spaces/DiscreteControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <memory>
#include <random>

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace pushgrasp::app {

namespace {

core::ObjectPose decode(const ob::State* s) {
  const auto* c = s->as<ob::CompoundState>();
  const auto* xy = c->as<ob::RealVectorStateSpace::StateType>(0);
  const auto* o = c->as<ob::DiscreteStateSpace::StateType>(1);
  return {xy->values[0], xy->values[1], o->value};
}

void encode(const core::ObjectPose& p, ob::State* s) {
  auto* c = s->as<ob::CompoundState>();
  c->as<ob::RealVectorStateSpace::StateType>(0)->values[0] = p.x;
  c->as<ob::RealVectorStateSpace::StateType>(0)->values[1] = p.y;
  c->as<ob::DiscreteStateSpace::StateType>(1)->value = p.ori;
}

// (x, y) x orientation index with the planner's pose distance
class PoseSpace : public ob::CompoundStateSpace {
 public:
  PoseSpace(const planning::Planner& planner, double sx, double sy) : planner_(planner) {
    setName("PushgraspPose");
    auto xy = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds b(2);
    b.setLow(0, 0), b.setHigh(0, sx), b.setLow(1, 0), b.setHigh(1, sy);
    xy->setBounds(b);
    addSubspace(xy, 1.0);
    addSubspace(std::make_shared<ob::DiscreteStateSpace>(0, 71), 0.03);
    lock();
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    return planner_.distance(decode(a), decode(b));
  }

 private:
  const planning::Planner& planner_;
};

class PoseGoal : public ob::GoalRegion {
 public:
  PoseGoal(const ob::SpaceInformationPtr& si, const planning::Planner& planner,
           const core::ObjectPose& goal)
      : ob::GoalRegion(si), planner_(planner), goal_(goal) {
    setThreshold(planner.params().goal_threshold_m);
  }
  double distanceGoal(const ob::State* s) const override {
    return planner_.distance(decode(s), goal_);
  }

 private:
  const planning::Planner& planner_;
  core::ObjectPose goal_;
};

}  // namespace

bool haveOmpl() { return true; }

void seedOmpl(std::uint64_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed & 0xffffffffu));
}

OmplResult omplSolve(const planning::Planner& planner, const core::ObjectPose& start,
                     const core::ObjectPose& goal, std::uint64_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto t0 = std::chrono::steady_clock::now();
  const auto& prob = planner.problem();
  const auto& model = *prob.push_model;
  const double L = prob.table.push_length_m;
  auto space = std::make_shared<PoseSpace>(planner, prob.table.size_x_m, prob.table.size_y_m);
  auto controls = std::make_shared<oc::DiscreteControlSpace>(space, 0, model.parts() - 1);
  auto si = std::make_shared<oc::SpaceInformation>(space, controls);
  si->setStateValidityChecker([&planner](const ob::State* s) {
    const auto p = decode(s);
    return planner.stateValid(p);
  });
  std::mt19937_64 rng(seed);
  int propagations = 0;
  si->setStatePropagator([&](const ob::State* s, const oc::Control* c, double,
                             ob::State* result) {
    ++propagations;
    const auto p = decode(s);
    const int part = c->as<oc::DiscreteControlSpace::ControlType>()->value;
    core::ObjectPose out{-1, -1, p.ori};  // invalid: the push is not possible
    if (planner.pushRoll(p, part) >= 0) {
      const auto o = model.sample(p.ori, part, rng);
      if (o.probability > 0) {
        const auto s2 = core::applyLocalOutcome(p, o.cell, o.ori, L);
        if (planner.pushClear(p, part, s2)) out = s2;
      }
    }
    encode(out, result);
  });
  si->setPropagationStepSize(1.0);
  si->setMinMaxControlDuration(1, 1);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s0(space);
  encode(start, s0.get());
  pdef->addStartState(s0);
  pdef->setGoal(std::make_shared<PoseGoal>(si, planner, goal));
  oc::RRT rrt(si);
  rrt.setGoalBias(planner.params().goal_bias);
  rrt.setIntermediateStates(false);
  rrt.setProblemDefinition(pdef);
  rrt.setup();
  const int max_targets = planner.params().max_targets;
  const auto deadline =
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(planner.params().time_limit_s));
  ob::PlannerTerminationCondition ptc([&] {
    return propagations >= max_targets || std::chrono::steady_clock::now() > deadline ||
           pdef->hasExactSolution();
  });
  rrt.solve(ptc);
  OmplResult r;
  r.solved = pdef->hasExactSolution();
  r.targets = propagations;
  ob::PlannerData data(si);
  rrt.getPlannerData(data);
  r.tree_nodes = static_cast<int>(data.numVertices());
  if (r.solved) {
    auto path = pdef->getSolutionPath()->as<oc::PathControl>();
    r.path_nodes = static_cast<int>(path->getStateCount());
  }
  r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace pushgrasp::app
