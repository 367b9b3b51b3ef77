// Orders the squeeze pairs of LubricationSplitting so that its Gauss-Seidel passes can run
// on several threads and still give the same result on any number of threads.
//
// The box is cut into blocks in y and z (never x: across the Lees-Edwards boundary the x
// position of an image is shifted, y and z are plain periodic). Blocks are at least as wide
// as the longest lubricated pair, so a pair's two particles lie in the same or in adjacent
// blocks; the pair belongs to the lower of the two in each direction and so touches only
// the particles of its block and of the next one up in y and z. With an even number (>= 4)
// of blocks in a direction, blocks of equal parity in y and z (one of four colours) touch
// disjoint particles: the pairs of the blocks of one colour can be swept concurrently, one
// block per thread. The order of the pairs (colour, block, then the list's order) does not
// depend on the thread count, so neither does the result.
#pragma once

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class PairBlocks {
 public:
  // Orders `pairs` block by block, colour by colour (within a block in the list's order):
  // the d-th pair of the order is pairs[source()[d]]. `reach` is the largest centre distance
  // a pair can have (blocks are at least that wide). The pairs are not copied: the order is
  // an index, so that LubricationSplitting builds its working records in one pass.
  void order(const std::vector<SqueezePair>& pairs, const Particles& p, const Box& box,
             double reach);
  const std::vector<std::int32_t>& source() const { return source_; }

  int colours() const { return colours_; }
  // Blocks of colour c are first_block(c) .. first_block(c + 1) - 1; the pairs of block b
  // are the d-th of the order for d in [pair_begin(b), pair_begin(b + 1)).
  int first_block(int c) const { return c * blocks_per_colour_; }
  std::size_t pair_begin(int b) const { return start_[static_cast<std::size_t>(b)]; }
  int blocks() const { return colours_ * blocks_per_colour_; }
  int blocks_y() const { return nb_[0]; }
  int blocks_z() const { return nb_[1]; }

 private:
  int nb_[2] = {1, 1};  // blocks in y and z: 1 or an even number >= 4
  int colours_ = 1, blocks_per_colour_ = 1;
  std::vector<std::size_t> start_;             // blocks() + 1
  std::vector<std::size_t> counts_;            // per thread and block: count, then position
  std::vector<std::int32_t> key_;              // block of each input pair
  std::vector<std::int32_t> source_;           // input index of the d-th pair of the order
  std::vector<int> cell_y_, cell_z_, number_;  // block of each particle; number of a (y, z) block
};

}  // namespace densus
