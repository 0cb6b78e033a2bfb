// The R factor of a tall matrix fed block by block: R of qr([A_1; A_2; ...]) in O(cols²) memory.
// Rᵀ R = Aᵀ A, and R has the same singular values and right singular vectors as A, without the
// squared condition number of forming AᵀA: the right null vector of a stacked system (IDQ's L,
// Daniilidis' T) is found to the precision of an SVD of the whole stack.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

namespace handeye {

template <int Cols>
class StreamingQr {
 public:
  using Square = Eigen::Matrix<double, Cols, Cols>;

  // Appends rows; `block` has Cols columns and any number of rows.
  template <typename Derived>
  void Add(const Eigen::MatrixBase<Derived>& block) {
    for (Eigen::Index r = 0; r < block.rows(); ++r) {
      buffer_.row(Cols + pending_) = block.row(r);
      if (++pending_ == kBufferedRows) Fold();
    }
  }

  // Upper-triangular R with Rᵀ R = Aᵀ A for all rows added so far.
  Square R() {
    Fold();
    return buffer_.template topRows<Cols>();
  }

 private:
  static constexpr int kBufferedRows = 16 * Cols;  // rows folded into R at a time

  // buffer_ = [R; pending rows] -> [R'; 0].
  void Fold() {
    if (pending_ == 0) return;
    const Eigen::Index rows = Cols + pending_;
    Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, Cols>> qr(buffer_.topRows(rows));
    buffer_.template topRows<Cols>() =
        qr.matrixQR().template topRows<Cols>().template triangularView<Eigen::Upper>();
    pending_ = 0;
  }

  Eigen::Matrix<double, Cols + kBufferedRows, Cols> buffer_ =
      Eigen::Matrix<double, Cols + kBufferedRows, Cols>::Zero();
  int pending_ = 0;
};

}  // namespace handeye
