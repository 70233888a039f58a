#include <box2d/box2d.h>

#include <cassert>
#include <cmath>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/task_check.hpp>
#include <wallfollow/world.hpp>

namespace wallfollow {

World::World(const Map& map, const WorldConfig& config)
    : config_(config), world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  assert(config.substeps > 0 && config.control_period > 0);
  // One static body carries every wall fixture, so Box2D's island search stays trivial.
  b2BodyDef def;
  walls_ = world_->CreateBody(&def);
  for (const Box& b : map.boxes) {
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(b.half_length), static_cast<float>(b.half_width),
                   b2Vec2(static_cast<float>(b.center.x), static_cast<float>(b.center.y)),
                   static_cast<float>(b.angle));
    walls_->CreateFixture(&shape, 0.0f);
  }
  for (const Circle& c : map.circles) {
    b2CircleShape shape;
    shape.m_p.Set(static_cast<float>(c.center.x), static_cast<float>(c.center.y));
    shape.m_radius = static_cast<float>(c.radius);
    walls_->CreateFixture(&shape, 0.0f);
  }
  Reset(Pose{});
}

World::~World() = default;

void World::Reset(const Pose& pose) {
  // Every placement passes here (tasks, spawns, Python): Box2D asserts on what float32 cannot hold.
  if (!PoseRepresentable(pose)) {
    throw InputError("start pose", "finite numbers within +-" + FormatDouble(kMaxPoseValue) +
                                       " (meters, radians), got (" + FormatDouble(pose.x) + ", " +
                                       FormatDouble(pose.y) + ", " + FormatDouble(pose.yaw) + ")");
  }
  if (robot_ != nullptr) world_->DestroyBody(robot_);
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(pose.x), static_cast<float>(pose.y));
  def.angle = static_cast<float>(pose.yaw);
  def.allowSleep = false;
  robot_ = world_->CreateBody(&def);
  b2CircleShape shape;
  shape.m_radius = static_cast<float>(config_.robot_radius);
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.density = static_cast<float>(config_.robot_density);
  fixture.friction = 0.0f;
  robot_->CreateFixture(&fixture);
}

void World::Step(double v, double w, double clearance) {
  // Box2D's polygon skin (b2_polygonRadius, 0.01 m) and its linear slop (0.005 m), with margin.
  constexpr double kTouchSlack = 0.02;  // meters
  world_->SetContinuousPhysics(std::abs(v) * config_.control_period >=
                               clearance - config_.robot_radius - kTouchSlack);
  const float dt = static_cast<float>(config_.control_period / config_.substeps);
  for (int k = 0; k < config_.substeps; ++k) {
    const float yaw = robot_->GetAngle();
    robot_->SetLinearVelocity(
        b2Vec2(static_cast<float>(v) * std::cos(yaw), static_cast<float>(v) * std::sin(yaw)));
    robot_->SetAngularVelocity(static_cast<float>(w));
    world_->Step(dt, config_.velocity_iterations, config_.position_iterations);
  }
}

Pose World::pose() const {
  const b2Vec2 p = robot_->GetPosition();
  return {p.x, p.y, robot_->GetAngle()};
}

bool World::InContact() const {
  for (const b2ContactEdge* e = robot_->GetContactList(); e != nullptr; e = e->next) {
    if (e->contact->IsTouching()) return true;
  }
  return false;
}

}  // namespace wallfollow
