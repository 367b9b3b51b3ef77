#include "core/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace densus {

namespace {

struct CellGrid {
  Vec3i n;
  Vec3 width;
  std::vector<std::int32_t> start;  // size cells+1
  std::vector<std::int32_t> items;  // particle indices sorted by cell
  int index(int cx, int cy, int cz) const { return (cx * n.y() + cy) * n.z() + cz; }
};

CellGrid bin(const Particles& p, const Box& box, double rc) {
  CellGrid g;
  const Vec3& L = box.edges();
  for (int d = 0; d < 3; ++d) {
    g.n[d] = std::max(1, static_cast<int>(std::floor(L[d] / rc)));
    g.width[d] = L[d] / g.n[d];
  }
  const int cells = g.n.prod();
  std::vector<std::int32_t> cell_of(p.x.size());
  g.start.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(p.x[i][d] / g.width[d]), 0, g.n[d] - 1);
    cell_of[i] = g.index(c[0], c[1], c[2]);
    ++g.start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (int c = 0; c < cells; ++c) g.start[c + 1] += g.start[c];
  g.items.resize(p.x.size());
  std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < p.x.size(); ++i)
    g.items[static_cast<std::size_t>(fill[cell_of[i]]++)] = static_cast<std::int32_t>(i);
  return g;
}

int wrap_index(int c, int n) { return ((c % n) + n) % n; }
// floor(c / n) for n > 0: the periodic image of unwrapped cell index c.
int floor_div(int c, int n) { return c >= 0 ? c / n : -((-c + n - 1) / n); }

}  // namespace

NeighbourList::NeighbourList(double skin, double gap_rel) : skin_(skin), gap_rel_(gap_rel) {
  require(std::isfinite(skin) && skin > 0, "skin", skin, "finite and > 0 (units of a)");
  require(std::isfinite(gap_rel) && gap_rel >= 0, "neighbour gap cut-off", gap_rel,
          "finite and >= 0 (units of min(a_i, a_j))");
}

bool NeighbourList::needs_rebuild(const Particles& p, const Box& box) const {
  if (p.size() != n_at_build_) return true;
  double max2 = 0;
  const auto n = static_cast<std::ptrdiff_t>(p.x.size());
#pragma omp parallel for reduction(max : max2) schedule(static) if (n >= kMinParallel)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 d = p.x[i] - x_at_build_[i];
    box.minimum_image(d);
    max2 = std::max(max2, d.squaredNorm());
  }
  const double doff = std::abs(box.unwrapped_offset() - offset_at_build_);
  return 2 * std::sqrt(max2) + 3 * doff > skin_;
}

void NeighbourList::build(const Particles& p, const Box& box) {
  const Index n = p.size();
  double amax = 0;
  for (double a : p.radius) amax = std::max(amax, a);
  const double rc = 2 * amax + gap_rel_ * amax + skin_;
  const Vec3& L = box.edges();
  for (int d = 0; d < 3; ++d)
    require(L[d] >= 2 * rc, std::string("box edge L") + "xyz"[d], L[d],
            ">= 2 x the neighbour range (" + std::to_string(2 * rc) +
                ") so that each pair has one nearest image");
  const CellGrid g = bin(p, box, rc);

  std::vector<std::int64_t> counts(static_cast<std::size_t>(n) + 1, 0);
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::int32_t>> chunk(static_cast<std::size_t>(nthreads));

#pragma omp parallel num_threads(nthreads)
  {
    auto& mine = chunk[static_cast<std::size_t>(omp_get_thread_num())];
    mine.clear();
    std::vector<std::int32_t> cand;
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      const Vec3& xi = p.x[i];
      const double ai = p.radius[i];
      int c[3];
      for (int d = 0; d < 3; ++d)
        c[d] = std::clamp(static_cast<int>(xi[d] / g.width[d]), 0, g.n[d] - 1);
      cand.clear();
      // Members of one rigid body never interact: leave their pairs out of the list.
      const std::int32_t body_i = p.body.empty() ? -1 : p.body[static_cast<std::size_t>(i)];
      // Wall particles never interact with each other: within one wall they do not move
      // relative to each other, and the two walls meet only across the periodic boundary.
      const bool wall_i = !p.wall.empty() && p.wall[static_cast<std::size_t>(i)] != 0;
      // Each visited cell is seen through one periodic image, whose shift is added to its
      // particles' positions: no minimum image per candidate (three divisions and roundings,
      // most of a build's time), and only the pairs in range are sorted. Since the box is at
      // least 2 rc wide, a partner in range is in range through one image only; a cell that is
      // visited twice (3 cells across a box of 2) is seen through two different images.
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy2 = c[1] + dy;
        const int ky = cy2 < 0 ? -1 : (cy2 >= g.n.y() ? 1 : 0);
        const int cy = wrap_index(cy2, g.n.y());
        // Row cy seen through image ky sits shifted by ky * offset in x.
        const double shift = ky * box.le_offset();
        const double sy = ky * L.y();
        const int x_lo = static_cast<int>(std::floor((xi.x() - rc - shift) / g.width.x()));
        const int x_hi = static_cast<int>(std::floor((xi.x() + rc - shift) / g.width.x()));
        for (int cxu = x_lo; cxu <= x_hi; ++cxu) {
          const int cx = wrap_index(cxu, g.n.x());
          const double sx = shift + floor_div(cxu, g.n.x()) * L.x();
          for (int czu = c[2] - 1; czu <= c[2] + 1; ++czu) {
            const int cz = wrap_index(czu, g.n.z());
            const double sz = floor_div(czu, g.n.z()) * L.z();
            const int cell = g.index(cx, cy, cz);
            for (std::int32_t s = g.start[cell]; s < g.start[cell + 1]; ++s) {
              const std::int32_t j = g.items[static_cast<std::size_t>(s)];
              if (j <= i || (body_i >= 0 && p.body[static_cast<std::size_t>(j)] == body_i) ||
                  (wall_i && p.wall[static_cast<std::size_t>(j)] != 0))
                continue;
              const Vec3& xj = p.x[static_cast<std::size_t>(j)];
              const double dx = xj.x() + sx - xi.x(), ddy = xj.y() + sy - xi.y(),
                           dz = xj.z() + sz - xi.z();
              const double aj = p.radius[static_cast<std::size_t>(j)];
              const double range = ai + aj + gap_rel_ * std::min(ai, aj) + skin_;
              if (dx * dx + ddy * ddy + dz * dz < range * range) cand.push_back(j);
            }
          }
        }
      }
      std::sort(cand.begin(), cand.end());
      // (A partner met twice would be one in range through two images: a box under 2 rc.)
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      mine.insert(mine.end(), cand.begin(), cand.end());
      const auto kept = static_cast<std::int64_t>(cand.size());
      counts[static_cast<std::size_t>(i) + 1] = kept;
    }
  }

  std::vector<std::int64_t> offsets(static_cast<std::size_t>(n) + 1, 0);
  for (Index i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + counts[i + 1];
  const auto total = static_cast<std::size_t>(offsets[n]);
  // The new arrays are sized here and every entry written below, by the threads: a vector
  // constructed with its values would be filled twice, on one thread.
  std::vector<std::int32_t> partners;
  std::vector<Vec3> state;
  std::vector<double> impulse, impulse_before;
  partners.swap(spare_partners_);
  state.swap(spare_state_);
  impulse.swap(spare_impulse_);
  impulse_before.swap(spare_impulse_before_);
  partners.resize(total);
  state.resize(total);
  impulse.resize(total);
  impulse_before.resize(total);
  const bool carry = n_at_build_ == n;
#pragma omp parallel num_threads(nthreads)
  {
    // Each thread's partners (its static range of i, in order) go after the earlier threads'.
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::size_t at = 0;
    for (std::size_t t = 0; t < tid; ++t) at += chunk[t].size();
    std::copy(chunk[tid].begin(), chunk[tid].end(),
              partners.begin() + static_cast<std::ptrdiff_t>(at));
#pragma omp barrier
    // Carry the per-pair state over: both lists are sorted by (i, j), so merge row by row.
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      std::int64_t a = carry ? offsets_[i] : 0;
      const std::int64_t a_end = carry ? offsets_[i + 1] : 0;
      for (std::int64_t b = offsets[i]; b < offsets[i + 1]; ++b) {
        while (a < a_end && partners_[a] < partners[b]) ++a;
        if (a < a_end && partners_[a] == partners[b]) {
          impulse[b] = impulse_[a];
          impulse_before[b] = impulse_before_[a];
          state[b] = state_[a++];
        } else {
          impulse[b] = 0;
          impulse_before[b] = 0;
          state[b].setZero();
        }
      }
    }
  }
  // The old arrays are kept, with their capacity, for the next build.
  spare_partners_.swap(partners_);
  spare_state_.swap(state_);
  spare_impulse_.swap(impulse_);
  spare_impulse_before_.swap(impulse_before_);
  partners_.swap(partners);
  state_.swap(state);
  impulse_.swap(impulse);
  impulse_before_.swap(impulse_before);
  offsets_ = std::move(offsets);
  x_at_build_ = p.x;
  offset_at_build_ = box.unwrapped_offset();
  n_at_build_ = n;
  ++builds_;
  ++generation_;
}

void NeighbourList::permute(const std::vector<Index>& new_index) {
  if (n_at_build_ < 0) return;  // nothing listed yet
  const auto n = static_cast<std::size_t>(n_at_build_);
  if (new_index.size() != n)
    throw InputError("neighbour list: a reorder of " + std::to_string(new_index.size()) +
                     " particles, the list has " + std::to_string(n));
  // Count the pairs of each new row, then fill rows and sort each by partner.
  std::vector<std::int64_t> offsets(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const Index a = new_index[i], b = new_index[static_cast<std::size_t>(partners_[k])];
      ++offsets[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  struct Entry {
    std::int32_t j;
    std::int64_t from;  // index in the old list
    bool swapped;
  };
  std::vector<Entry> entries(partners_.size());
  std::vector<std::int64_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const Index a = new_index[i], b = new_index[static_cast<std::size_t>(partners_[k])];
      const auto row = static_cast<std::size_t>(std::min(a, b));
      entries[static_cast<std::size_t>(fill[row]++)] = {static_cast<std::int32_t>(std::max(a, b)),
                                                        k, a > b};
    }
  std::vector<std::int32_t> partners(entries.size());
  std::vector<Vec3> state(entries.size());
  std::vector<double> impulse(entries.size()), impulse_before(entries.size());
  for (std::size_t r = 0; r < n; ++r) {
    const auto first = entries.begin() + offsets[r], last = entries.begin() + offsets[r + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) { return x.j < y.j; });
    for (auto e = first; e != last; ++e) {
      const auto d = static_cast<std::size_t>(e - entries.begin());
      const auto from = static_cast<std::size_t>(e->from);
      partners[d] = e->j;
      state[d] = e->swapped ? Vec3(-state_[from]) : state_[from];
      impulse[d] = impulse_[from];
      impulse_before[d] = impulse_before_[from];
    }
  }
  std::vector<Vec3> x_at_build(n);
  for (std::size_t i = 0; i < n; ++i)
    x_at_build[static_cast<std::size_t>(new_index[i])] = x_at_build_[i];
  offsets_ = std::move(offsets);
  partners_ = std::move(partners);
  state_ = std::move(state);
  impulse_ = std::move(impulse);
  impulse_before_ = std::move(impulse_before);
  x_at_build_ = std::move(x_at_build);
  ++generation_;
}

void NeighbourList::set_pair_state(Index i, Index j, const Vec3& s, double impulse,
                                   double impulse_before) {
  if (i > j) std::swap(i, j);
  if (i < 0 || i >= n_at_build_)
    throw InputError("pair state: particle index " + std::to_string(i) + " out of range");
  const auto first = partners_.begin() + offsets_[i];
  const auto last = partners_.begin() + offsets_[i + 1];
  const auto it = std::lower_bound(first, last, static_cast<std::int32_t>(j));
  if (it == last || *it != j)
    throw InputError("pair state: pair (" + std::to_string(i) + ", " + std::to_string(j) +
                     ") is not within neighbour range");
  state_[static_cast<std::size_t>(it - partners_.begin())] = s;
  impulse_[static_cast<std::size_t>(it - partners_.begin())] = impulse;
  impulse_before_[static_cast<std::size_t>(it - partners_.begin())] = impulse_before;
}

}  // namespace densus
