#pragma once
// The view's binary frame: what the page draws 20 times a second, in as few
// bytes as it can read without parsing. Little-endian, packed:
//
//   header, 64 bytes:
//     u32 magic "ADV1"   u32 sequence   f64 sim_time_s
//     f32 real_time_factor   f32 speed (0 = as fast as possible)
//     u8 paused  u8 finished  u16 reserved
//     u32 drones  u32 obstacles
//     u32 orders  u32 pending  u32 delivered  u32 rejected  u32 collisions  u32 separation_losses
//     u32 reserved
//   then per drone, 28 bytes:
//     i32 id  f32 x  f32 y  f32 z (m)  f32 heading_deg  f32 ground speed (m/s)
//     u8 phase (the IDL's Phase)  u8 battery (0..255 of capacity)  u8 flags (1 returning, 2 serving an order)  u8 base
//   then per moving obstacle, 20 bytes: f32 x  f32 y (centre)  f32 width  f32 depth  f32 height (m)
//
// clients/view/www/view.js reads it with a DataView at the same offsets.
#include <cstdint>
#include <string>
#include <vector>

namespace autodrone::view {

inline constexpr std::uint32_t kFrameMagic = 0x31564441;  // "ADV1" read as little-endian bytes
inline constexpr std::size_t kFrameHeaderBytes = 64, kFrameDroneBytes = 28, kFrameObstacleBytes = 20;

struct FrameDrone {
  std::int32_t id = 0;
  float x = 0, y = 0, z = 0, heading_deg = 0, speed = 0;
  std::uint8_t phase = 0, battery = 0, flags = 0, base = 0;
};
struct FrameObstacle {
  float x = 0, y = 0, width = 0, depth = 0, height = 0;
};
struct FrameStatus {
  double sim_time = 0;
  float real_time_factor = 0, speed = 0;
  bool paused = false, finished = false;
  std::uint32_t orders = 0, pending = 0, delivered = 0, rejected = 0, collisions = 0, separation_losses = 0;
};

/// Encodes one frame (see the layout above).
std::string encode_frame(std::uint32_t sequence, const FrameStatus& status, const std::vector<FrameDrone>& drones,
                         const std::vector<FrameObstacle>& obstacles);

/// Decodes a frame encoded by encode_frame; false if it is not one (wrong
/// magic or size). For tests and tools: the page has its own reader.
bool decode_frame(const std::string& bytes, std::uint32_t& sequence, FrameStatus& status, std::vector<FrameDrone>& drones,
                  std::vector<FrameObstacle>& obstacles);

}  // namespace autodrone::view
