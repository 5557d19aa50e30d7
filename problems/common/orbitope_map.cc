#include "problems/common/orbitope_map.h"

namespace certigeo::problems {

void AddOrbitopeMap(int block, int first_var, std::vector<sdp::SparseBlockMatrix>* A,
                    double sign) {
  // For a_rc, the (row, col, coef) of its terms in the upper triangle of L(A).
  struct Term { int row, col; double coef; };
  const std::vector<Term> terms[9] = {
      /*a11*/ {{0, 0, 1}, {1, 1, 1}, {2, 2, -1}, {3, 3, -1}},
      /*a12*/ {{0, 3, -1}, {1, 2, 1}},
      /*a13*/ {{0, 2, 1}, {1, 3, 1}},
      /*a21*/ {{0, 3, 1}, {1, 2, 1}},
      /*a22*/ {{0, 0, 1}, {1, 1, -1}, {2, 2, 1}, {3, 3, -1}},
      /*a23*/ {{0, 1, -1}, {2, 3, 1}},
      /*a31*/ {{0, 2, -1}, {1, 3, 1}},
      /*a32*/ {{0, 1, 1}, {2, 3, 1}},
      /*a33*/ {{0, 0, 1}, {1, 1, -1}, {2, 2, -1}, {3, 3, 1}},
  };
  for (int k = 0; k < 9; ++k) {
    for (const Term& t : terms[k]) (*A)[first_var + k].Add(block, t.row, t.col, sign * t.coef);
  }
}

}  // namespace certigeo::problems
