// A particle's state as bytes, to move it to another process (migration), to copy it as a ghost,
// or to gather every particle at the root for the outputs and checkpoints. Which fields go where
// is declared with the fields, in Particles::fields (flags field::migrated, field::ghost).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "slagdem/particles.hpp"

namespace slagdem::parallel {

// Everything a particle carries (the migrated fields: identity, kinematics, the forces of the step
// just done, radius, material, neighbour-build position, wall flag) and its wall contact histories.
void pack_particle(const Particles& p, std::size_t i, std::string& out);
// Appends the particle packed at `pos` of `in` to p (mass and inertia from `density` [kg/m^3] of
// its material) and advances pos.
void unpack_particle(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density);

// What a ghost needs (the ghost fields: id, x, v, omega, radius, material, neighbour-build
// position); at the ghost the others are zero but mass and inertia, from `density`.
void pack_ghost(const Particles& p, std::size_t i, std::string& out);
void unpack_ghost(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density);

// Room for n particles in every array (before appending many).
void reserve_particles(Particles& p, std::size_t n);

// Keeps particles keep[0], keep[1], ... (indices in increasing order) and drops the others.
void keep_particles(Particles& p, const std::vector<std::uint32_t>& keep);
// Drops every particle from index n on (the ghosts behind the n owned particles).
void truncate_particles(Particles& p, std::size_t n);

// Plain values appended to and read from byte strings.
template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T get(const std::string& in, std::size_t& pos) {
  T v;
  std::memcpy(&v, in.data() + pos, sizeof(T));
  pos += sizeof(T);
  return v;
}

}  // namespace slagdem::parallel
