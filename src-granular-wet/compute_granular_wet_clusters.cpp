/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/clusters (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_clusters.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_granular_wet_state.h"
#include "force.h"
#include "pair_granular_wet.h"
#include "update.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;

ComputeGranularWetClusters::ComputeGranularWetClusters(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute granular/wet/clusters takes no arguments: compute ID all granular/wet/clusters");
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/clusters must use group all");
  vector_flag = 1;
  size_vector = 3;
  extvector = 0;
  vector = values;
}

void ComputeGranularWetClusters::init()
{
  pair = PairGranularWet::in_use(lmp, style);
}

// gather a variable-length vector of tags from every rank onto every rank
static std::vector<tagint> allgather(const std::vector<tagint> &mine, MPI_Comm world, int nprocs)
{
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<tagint> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), n, MPI_LMP_TAGINT, all.data(), counts.data(), displs.data(),
                 MPI_LMP_TAGINT, world);
  return all;
}

void ComputeGranularWetClusters::compute_vector()
{
  invoked_vector = update->ntimestep;
  std::vector<tagint> tags(atom->tag, atom->tag + atom->nlocal);
  std::vector<tagint> bonds;    // pairs of tags
  pair = PairGranularWet::in_use(lmp, style);
  if (FixGranularWetState *store = pair->state_store())
    store->for_each_record([&](int i, tagint other, const granular_wet::PairState &s) {
      if (s.bridge != 0.0) {
        bonds.push_back(atom->tag[i]);
        bonds.push_back(other);
      }
    });
  const std::vector<tagint> all_tags = allgather(tags, world, comm->nprocs);
  const std::vector<tagint> all_bonds = allgather(bonds, world, comm->nprocs);

  std::unordered_map<tagint, int> index;
  index.reserve(all_tags.size());
  for (size_t k = 0; k < all_tags.size(); k++) index[all_tags[k]] = static_cast<int>(k);
  std::vector<int> parent(all_tags.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t k = 0; k + 1 < all_bonds.size(); k += 2) {
    auto a = index.find(all_bonds[k]), b = index.find(all_bonds[k + 1]);
    if (a == index.end() || b == index.end()) continue;
    const int ra = root(a->second), rb = root(b->second);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<int> size(all_tags.size(), 0);
  for (size_t k = 0; k < all_tags.size(); k++) size[root(static_cast<int>(k))]++;
  double clusters = 0, largest = 0, isolated = 0;
  for (int s : size) {
    if (s == 0) continue;
    clusters += 1;
    largest = std::max(largest, static_cast<double>(s));
    if (s == 1) isolated += 1;
  }
  values[0] = clusters;
  values[1] = largest;
  values[2] = isolated;
}
