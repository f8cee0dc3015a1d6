// Room: physics (see physics.hpp). Box2D 2.4 stays in this file.
#include "physics.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <numbers>

namespace autodrone::sim {
namespace {

constexpr std::uint16_t kDroneBit0 = 1u << 8;  // drones on layer k: bit 8 + k

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }

// Records contacts as they begin; the world reads them after the step.
class ContactLog : public b2ContactListener {
 public:
  std::vector<Contact> begun;
  void BeginContact(b2Contact* c) override {
    const auto a = c->GetFixtureA()->GetBody()->GetUserData().pointer, b = c->GetFixtureB()->GetBody()->GetUserData().pointer;
    // user data: drone id + 1, or 0 for obstacles
    if (a == 0 && b == 0) return;
    if (a && b) begun.push_back({static_cast<int>(a) - 1, static_cast<int>(b) - 1});
    else begun.push_back({static_cast<int>(a ? a : b) - 1, -1});
  }
};

}  // namespace

std::uint16_t layer_bits(std::span<const double> layers, double height) {
  std::uint16_t bits = 0;
  for (std::size_t k = 0; k < layers.size(); ++k)
    if (height > layers[k]) bits = static_cast<std::uint16_t>(bits | (1u << k));
  return bits;
}

struct Physics::Impl {
  b2World world{b2Vec2(0, 0)};
  ContactLog contacts;
  std::vector<b2Body*> statics, movers, drones;
};

Physics::Physics(bool continuous) : impl_(std::make_unique<Impl>()) {
  impl_->world.SetContactListener(&impl_->contacts);
  impl_->world.SetContinuousPhysics(continuous);
}
Physics::~Physics() = default;
Physics::Physics(Physics&&) noexcept = default;
Physics& Physics::operator=(Physics&&) noexcept = default;

void Physics::set_statics(std::span<const StaticBox> boxes) {
  for (b2Body* b : impl_->statics) impl_->world.DestroyBody(b);
  impl_->statics.clear();
  // One static body holds every box as a fixture. Box2D 2.4 walks its whole
  // body list at every step (island flags in Solve, then ClearForces): with a
  // body per box, the 36 600 boxes of a 512 x 512 map with 20 % random
  // obstacles were 95 % of the run. Fixtures cost only their broad-phase proxy.
  b2Body* body = nullptr;
  for (const StaticBox& r : boxes) {
    if (r.layer_bits == 0) continue;
    if (!body) {
      b2BodyDef def;
      def.type = b2_staticBody;
      body = impl_->world.CreateBody(&def);
      impl_->statics.push_back(body);
    }
    b2PolygonShape box;
    const double p = r.cell;
    const float hw = static_cast<float>((r.x1 - r.x0 + 1) * p / 2), hh = static_cast<float>((r.y1 - r.y0 + 1) * p / 2);
    box.SetAsBox(hw, hh, b2Vec2(static_cast<float>(r.x0 * p) + hw, static_cast<float>(r.y0 * p) + hh), 0);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.filter.categoryBits = r.layer_bits;
    fd.filter.maskBits = 0xFF00;
    body->CreateFixture(&fd);
  }
}

int Physics::add_mover(const Vec2& at, double width, double depth, std::uint16_t bits) {
  b2BodyDef def;
  def.type = b2_kinematicBody;
  def.position.Set(static_cast<float>(at.x()), static_cast<float>(at.y()));
  b2Body* body = impl_->world.CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(width / 2), static_cast<float>(depth / 2));
  b2FixtureDef fd;
  fd.shape = &box;
  fd.filter.categoryBits = bits;
  fd.filter.maskBits = 0xFF00;
  body->CreateFixture(&fd);
  impl_->movers.push_back(body);
  return static_cast<int>(impl_->movers.size()) - 1;
}

void Physics::place_mover(int id, const Vec2& at) {
  b2Body* b = impl_->movers[static_cast<std::size_t>(id)];
  b->SetTransform(to_b2(at), 0);
  b->SetLinearVelocity(b2Vec2(0, 0));
}

void Physics::set_mover_velocity(int id, const Vec2& v) { impl_->movers[static_cast<std::size_t>(id)]->SetLinearVelocity(to_b2(v)); }

int Physics::add_drone(const Vec2& at, double radius, double mass) {
  const int id = static_cast<int>(impl_->drones.size());
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(at.x()), static_cast<float>(at.y()));
  def.fixedRotation = true;
  def.enabled = false;  // parked
  def.userData.pointer = static_cast<std::uintptr_t>(id + 1);
  b2Body* body = impl_->world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(radius);
  b2FixtureDef fd;
  fd.shape = &circle;
  fd.density = static_cast<float>(mass / (std::numbers::pi * radius * radius));
  fd.filter.categoryBits = kDroneBit0;
  fd.filter.maskBits = static_cast<std::uint16_t>(kDroneBit0 | 1u);
  body->CreateFixture(&fd);
  impl_->drones.push_back(body);
  enabled_.push_back(0);
  return id;
}

void Physics::set_drone_enabled(int id, bool enabled) {
  impl_->drones[static_cast<std::size_t>(id)]->SetEnabled(enabled);
  enabled_[static_cast<std::size_t>(id)] = enabled;
}

Vec2f Physics::drone_position(int id) const {
  const b2Vec2 p = impl_->drones[static_cast<std::size_t>(id)]->GetPosition();
  return {p.x, p.y};
}
Vec2f Physics::drone_velocity(int id) const {
  const b2Vec2 v = impl_->drones[static_cast<std::size_t>(id)]->GetLinearVelocity();
  return {v.x, v.y};
}
void Physics::set_drone_velocity(int id, const Vec2& v) { impl_->drones[static_cast<std::size_t>(id)]->SetLinearVelocity(to_b2(v)); }
void Physics::stop_drone(int id) { impl_->drones[static_cast<std::size_t>(id)]->SetLinearVelocity(b2Vec2(0, 0)); }
void Physics::place_drone(int id, const Vec2& at) { impl_->drones[static_cast<std::size_t>(id)]->SetTransform(to_b2(at), 0); }

void Physics::set_drone_mass(int id, double mass) {
  b2Body* b = impl_->drones[static_cast<std::size_t>(id)];
  b2MassData md;
  b->GetMassData(&md);
  md.I *= static_cast<float>(mass) / std::max(md.mass, 1e-6f);
  md.mass = static_cast<float>(mass);
  b->SetMassData(&md);
}

void Physics::set_drone_layer(int id, int layer) {
  b2Filter f;
  f.categoryBits = static_cast<std::uint16_t>(layer < 0 ? 0u : kDroneBit0 << layer);
  f.maskBits = static_cast<std::uint16_t>(layer < 0 ? 0u : (kDroneBit0 << layer) | (1u << layer));
  impl_->drones[static_cast<std::size_t>(id)]->GetFixtureList()->SetFilterData(f);
}

void Physics::step(double dt) {
  // Flight is velocity-controlled and contacts are events to count, not to
  // resolve precisely: few solver iterations suffice.
  impl_->world.Step(static_cast<float>(dt), 4, 2);
}

std::vector<Contact> Physics::take_contacts() {
  std::vector<Contact> out;
  out.swap(impl_->contacts.begun);
  return out;
}

}  // namespace autodrone::sim
