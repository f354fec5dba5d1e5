#pragma once
// The interior-point method's Newton matrix K = P + G^T diag(w) G + reg I for the planner's
// QPs, solved through their structure: the primary unknowns (num_blocks blocks of
// block_size, the waypoints) couple only within `bandwidth` blocks of each other, and every
// other unknown (a penalty's slack) appears in P only on its diagonal and beside primaries,
// and in at most one row of G per row. The slacks are eliminated (their block of K is
// diagonal), and the Schur complement, banded, is factorized by a banded Cholesky: no
// allocation per iteration and O(n b^2) work, where a general sparse LDL^T spends most of
// its time assembling G^T W G.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace pourplan::planner {

class BandedKkt {
 public:
  /// Checks the structure of P (n x n) and G (p x n) and prepares the scatter lists; false
  /// (use a general solver) when it does not hold.
  bool Init(const Eigen::SparseMatrix<double>& P, const Eigen::SparseMatrix<double>& G, int block_size,
            int num_blocks, int bandwidth);
  /// Forms and factorizes K for the row weights w (size p) and regularisation reg; false when
  /// K is not positive definite.
  bool Factorize(const Eigen::VectorXd& w, double reg);
  /// Solves K x = b (size n).
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;

 private:
  // The lower band by rows: row i holds columns i - bw .. i contiguously (the columns before 0
  // of the first rows are zero padding), so that the factorization's and the forward solve's
  // inner products run over contiguous memory.
  std::size_t Index(int i, int j) const { return static_cast<std::size_t>(i) * (bw_ + 1) + (j - i + bw_); }
  double& At(int i, int j) { return band_[Index(i, j)]; }  // i >= j
  double At(int i, int j) const { return band_[Index(i, j)]; }

  struct Entry {
    int i, j;  // primaries, i >= j
    double v;
  };
  struct Coupling {
    int slack;
    std::vector<std::pair<int, double>> p;  // P's entries between the slack and primaries
  };
  struct Row {
    int slack = -1;  // -1: primaries only
    double slack_coef = 0.0;
    std::vector<std::pair<int, double>> x;  // primary entries
  };
  int n_ = 0, np_ = 0, bw_ = 0;
  std::vector<Entry> p_entries_;
  std::vector<double> p_slack_diag_;                            // P's diagonal at each slack
  std::vector<std::vector<std::pair<int, double>>> p_slack_x_;  // per slack: P(slack, primary)
  std::vector<Row> rows_;
  std::vector<std::vector<int>> slack_rows_;  // per slack: the rows it appears in
  std::vector<int> single_row_;  // per slack: its only row over primaries when P does not couple it, else -1
  // Per factorization: the band (lower, by rows), each slack's pivot and coupling.
  std::vector<double> band_;
  std::vector<double> kss_;
  std::vector<std::vector<std::pair<int, double>>> kxs_;
  std::vector<double> column_;  // the factorization's current column below the pivot
};

}  // namespace pourplan::planner
