#pragma once
// Deterministic sample values for every contract type, and a canonical text digest of a sample.
//
// make<T>(k) fills every field of T (sequences too) with values derived from k, so a receiver can
// regenerate what the sender published and compare field by field. digest() prints every field
// in IDL declaration order in a fixed format (integers decimal, floating point "%.9g" / "%.17g",
// sequences as "[a,b,...]"); the Cyclone DDS interop subscriber (tests/interop) prints the same
// format from independently generated C types, so equal digests mean equal samples.
#include <cstdint>
#include <string>

#include "flydar/dds/types.hpp"

namespace flydar::contract {

template <typename T>
T make(std::uint32_t k);

std::string digest(const msg::ImuSample& s);
std::string digest(const msg::RateEstimate& s);
std::string digest(const msg::RangeBatch& s);
std::string digest(const msg::PlanarScan& s);
std::string digest(const msg::Pose2DStamped& s);
std::string digest(const msg::OccupancyGrid& s);
std::string digest(const msg::Health& s);
std::string digest(const msg::TruthRate& s);
std::string digest(const msg::TruthPose& s);
std::string digest(const msg::TruthLaser& s);

// Index k a sample was made with (from its seq or stamp field).
std::uint32_t index_of(const msg::ImuSample& s);
std::uint32_t index_of(const msg::RateEstimate& s);
std::uint32_t index_of(const msg::RangeBatch& s);
std::uint32_t index_of(const msg::PlanarScan& s);
std::uint32_t index_of(const msg::Pose2DStamped& s);
std::uint32_t index_of(const msg::OccupancyGrid& s);
std::uint32_t index_of(const msg::Health& s);
std::uint32_t index_of(const msg::TruthRate& s);
std::uint32_t index_of(const msg::TruthPose& s);
std::uint32_t index_of(const msg::TruthLaser& s);

}  // namespace flydar::contract
