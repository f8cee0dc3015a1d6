#include "frame.hpp"

#include <bit>
#include <cstring>

namespace autodrone::view {
namespace {

static_assert(std::endian::native == std::endian::little, "frames are written in the machine's byte order, little-endian");

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <class T>
T get(const std::string& in, std::size_t& at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

}  // namespace

std::string encode_frame(std::uint32_t sequence, const FrameStatus& s, const std::vector<FrameDrone>& drones,
                         const std::vector<FrameObstacle>& obstacles) {
  std::string out;
  out.reserve(kFrameHeaderBytes + drones.size() * kFrameDroneBytes + obstacles.size() * kFrameObstacleBytes);
  put(out, kFrameMagic);
  put(out, sequence);
  put(out, s.sim_time);
  put(out, s.real_time_factor);
  put(out, s.speed);
  put<std::uint8_t>(out, s.paused);
  put<std::uint8_t>(out, s.finished);
  put<std::uint16_t>(out, 0);
  put(out, static_cast<std::uint32_t>(drones.size()));
  put(out, static_cast<std::uint32_t>(obstacles.size()));
  for (std::uint32_t v : {s.orders, s.pending, s.delivered, s.rejected, s.collisions, s.separation_losses}) put(out, v);
  put<std::uint32_t>(out, 0);
  for (const FrameDrone& d : drones) {
    put(out, d.id);
    for (float v : {d.x, d.y, d.z, d.heading_deg, d.speed}) put(out, v);
    for (std::uint8_t v : {d.phase, d.battery, d.flags, d.base}) put(out, v);
  }
  for (const FrameObstacle& o : obstacles)
    for (float v : {o.x, o.y, o.width, o.depth, o.height}) put(out, v);
  return out;
}

bool decode_frame(const std::string& in, std::uint32_t& sequence, FrameStatus& s, std::vector<FrameDrone>& drones,
                  std::vector<FrameObstacle>& obstacles) {
  if (in.size() < kFrameHeaderBytes) return false;
  std::size_t at = 0;
  if (get<std::uint32_t>(in, at) != kFrameMagic) return false;
  sequence = get<std::uint32_t>(in, at);
  s.sim_time = get<double>(in, at);
  s.real_time_factor = get<float>(in, at);
  s.speed = get<float>(in, at);
  s.paused = get<std::uint8_t>(in, at) != 0;
  s.finished = get<std::uint8_t>(in, at) != 0;
  at += 2;
  const std::uint32_t nd = get<std::uint32_t>(in, at), no = get<std::uint32_t>(in, at);
  if (in.size() != kFrameHeaderBytes + nd * kFrameDroneBytes + no * kFrameObstacleBytes) return false;
  for (std::uint32_t* v : {&s.orders, &s.pending, &s.delivered, &s.rejected, &s.collisions, &s.separation_losses}) *v = get<std::uint32_t>(in, at);
  at += 4;
  drones.assign(nd, {});
  for (FrameDrone& d : drones) {
    d.id = get<std::int32_t>(in, at);
    for (float* v : {&d.x, &d.y, &d.z, &d.heading_deg, &d.speed}) *v = get<float>(in, at);
    for (std::uint8_t* v : {&d.phase, &d.battery, &d.flags, &d.base}) *v = get<std::uint8_t>(in, at);
  }
  obstacles.assign(no, {});
  for (FrameObstacle& o : obstacles)
    for (float* v : {&o.x, &o.y, &o.width, &o.depth, &o.height}) *v = get<float>(in, at);
  return true;
}

}  // namespace autodrone::view
