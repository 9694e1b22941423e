// Subject-grouped k-fold split (DESIGN §5: no person or asset in two folds), for model selection on
// training data only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cylhon {

/// \brief The fold (0..k-1) of every item, such that all items of one group share a fold.
///
/// Groups are dealt per class (humans first) so each fold gets a share of both classes: the groups
/// of a class are shuffled (seeded), sorted largest first, and each goes to the fold holding the
/// fewest items of that class (then the fewest items overall). \param[in] groups   group key per
/// item (subject or asset id); "" means the item is its own group \param[in] classes  class per
/// item (1 human, 0 object) used for stratification \param[in] folds    k; the result uses min(k,
/// number of groups) folds \param[in] seed     seeds the shuffle
std::vector<int> SubjectGroupedFolds(const std::vector<std::string>& groups,
                                     const std::vector<int>& classes, int folds, uint64_t seed);

/// \brief The number of distinct groups ("" items counting one each).
int CountGroups(const std::vector<std::string>& groups);

}  // namespace cylhon
