// Basic value types shared by every part of the engine.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace gouge {

using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Quat = Eigen::Quaterniond;
using Index = std::int32_t;       // storage index of a particle (changes on re-ordering)
using ParticleId = std::int64_t;  // persistent identity of a particle (never changes)

}  // namespace gouge
