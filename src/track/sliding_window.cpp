// SPDX-License-Identifier: Apache-2.0
#include "track/sliding_window.hpp"

#include <algorithm>
#include <cmath>

#include "core/time_arith.hpp"
#include "geometry/so3.hpp"

namespace fidpose {
namespace {

using BlockSystem = Eigen::Matrix<double, 8, 8>;  // rows [J g r] of one block, as in pose_refine
constexpr int kShiftColumn = 6;
constexpr int kResidualColumn = 7;
constexpr int kMaxCapacity = 64;
constexpr int kMaxBlocks = 1 << 16;

// The prior's residual x (-) mean and its Jacobian with respect to x's perturbation.
Vec12 priorResidual(const TrackState& x, const TrackState& mean, Mat12* J) {
  const Vec12 e = stateDifference(x, mean);
  *J = Mat12::Identity();
  J->block<3, 3>(3, 3) = leftJacobianInverseSO3(e.segment<3>(3));
  return e;
}

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

Status SlidingWindow::init(const WindowOptions& options, const CameraModel& camera) {
  if (options.capacity_frames < 1 || options.capacity_frames > kMaxCapacity)
    return Status::failure(StatusCode::kInvalidArgument, "sliding window: capacity_frames not in 1..64");
  if (options.max_blocks_per_frame < 1 || options.max_blocks_per_frame > kMaxBlocks)
    return Status::failure(StatusCode::kInvalidArgument,
                           "sliding window: max_blocks_per_frame not in 1..65536");
  if (!positiveFinite(options.accel_psd) || !positiveFinite(options.angular_accel_psd))
    return Status::failure(StatusCode::kInvalidArgument,
                           "sliding window: acceleration PSDs must be positive");
  if (!positiveFinite(options.huber_sigmas))
    return Status::failure(StatusCode::kInvalidArgument, "sliding window: huber_sigmas must be positive");
  if (!positiveFinite(options.edge_shift_prior_px))
    return Status::failure(StatusCode::kInvalidArgument,
                           "sliding window: edge_shift_prior_px must be positive");
  options_ = options;
  camera_ = &camera;
  const auto k = static_cast<std::size_t>(options.capacity_frames);
  states_.reset(new TrackState[k]);
  trial_.reset(new TrackState[k + 1]);
  t_us_.reset(new std::int64_t[k]);
  block_counts_.reset(new int[k]);
  blocks_.reset(new ObservationBlock[k * static_cast<std::size_t>(options.max_blocks_per_frame)]);
  D_.reset(new Mat12[k + 1]);
  B_.reset(new Mat12[k + 1]);
  g_.reset(new Vec12[k + 1]);
  y_.reset(new Vec12[k + 1]);
  delta_.reset(new Vec12[k + 1]);
  llt_.reset(new Eigen::LLT<Mat12>[k + 1]);
  shift_.reset(new double[k]);
  trial_shift_.reset(new double[k + 1]);
  frame_shift_.reset(new FrameShift[k + 1]);
  clear();
  return Status::success();
}

void SlidingWindow::clear() {
  size_ = 0;
  head_ = 0;
  prior_mean_ = TrackState{};
  prior_information_.setZero();
  newest_cov_.setZero();
}

ObservationBlock* SlidingWindow::mutableBlocksOf(int i) const {
  const int slot = (head_ + i) % options_.capacity_frames;
  return &blocks_[static_cast<std::size_t>(slot) * static_cast<std::size_t>(options_.max_blocks_per_frame)];
}

const ObservationBlock* SlidingWindow::blocksOf(int i) const { return mutableBlocksOf(i); }

void SlidingWindow::storeBlocks(int i, const ObservationBlock* blocks, int count, int* dropped) {
  ObservationBlock* out = mutableBlocksOf(i);
  int kept = 0;
  int lost = 0;
  for (int b = 0; b < count; ++b) {
    if (kept == options_.max_blocks_per_frame) {
      ++lost;
      continue;
    }
    ObservationBlock& blk = out[kept];
    blk = blocks[b];
    if (blk.count < 1 || blk.count > ObservationBlock::kMaxPoints) continue;
    if (!blk.whitening_ready && !blk.whiten()) continue;  // not positive definite: left out
    ++kept;
  }
  block_counts_[static_cast<std::size_t>(i)] = kept;
  if (dropped != nullptr) *dropped = lost;
}

double SlidingWindow::dtAfter(int i) const {
  return secondsBetweenUs(t_us_[static_cast<std::size_t>(i + 1)], t_us_[static_cast<std::size_t>(i)]);
}

const TrackState& SlidingWindow::newest() const {
  return states_[static_cast<std::size_t>(std::max(size_ - 1, 0))];
}

std::int64_t SlidingWindow::newestTime() const {
  return t_us_[static_cast<std::size_t>(std::max(size_ - 1, 0))];
}

void SlidingWindow::start(std::int64_t t_us, const TrackState& initial, const Mat12& prior_information,
                          const ObservationBlock* blocks, int count, int* dropped) {
  clear();
  size_ = 1;
  states_[0] = initial;
  shift_[0] = 0.0;
  t_us_[0] = t_us;
  prior_mean_ = initial;
  prior_information_ = 0.5 * (prior_information + prior_information.transpose());
  storeBlocks(0, blocks, count, dropped);
}

Status SlidingWindow::push(std::int64_t t_us, const TrackState& initial, const ObservationBlock* blocks,
                           int count, int* dropped) {
  if (size_ == 0)
    return Status::failure(StatusCode::kInvalidArgument, "sliding window: push onto an empty window");
  if (t_us <= newestTime())
    return Status::failure(StatusCode::kInvalidArgument, "sliding window: frame times must increase");
  const int k = options_.capacity_frames;
  if (size_ == k) {
    // The factors that touch the oldest state (its prior, its frame, the motion to the next one), linearised
    // at the current estimates; the Schur complement of the oldest state is the prior of the next one.
    const TrackState& oldest = states_[0];
    const TrackState& next = k >= 2 ? states_[1] : initial;
    const double dt = secondsBetweenUs(k >= 2 ? t_us_[1] : t_us, t_us_[0]);
    Mat12 D0 = Mat12::Zero(), D1 = Mat12::Zero(), B0, Jp, Ja, Jb;
    Vec12 g0 = Vec12::Zero(), g1;
    const Vec12 ep = priorResidual(oldest, prior_mean_, &Jp);
    D0.noalias() += Jp.transpose() * prior_information_ * Jp;
    g0.noalias() -= Jp.transpose() * (prior_information_ * ep);
    double cost = 0.0;
    FrameShift eliminated;
    if (!addFrame(0, oldest, shift_[0], &D0, &g0, &cost, nullptr, &eliminated))
      return Status::failure(StatusCode::kDegenerate,
                             "sliding window: a point of the oldest frame is behind the camera");
    const Vec12 em = motionResidual(oldest, next, dt, &Ja, &Jb);
    const Mat12 Qi = processInformation(dt, options_.accel_psd, options_.angular_accel_psd);
    const Mat12 QiJa = Qi * Ja;
    const Mat12 QiJb = Qi * Jb;
    D0.noalias() += Ja.transpose() * QiJa;
    B0.noalias() = Ja.transpose() * QiJb;
    D1.noalias() = Jb.transpose() * QiJb;
    g0.noalias() -= QiJa.transpose() * em;
    g1.noalias() = -(QiJb.transpose() * em);
    Eigen::LLT<Mat12>& llt0 = llt_[0];
    llt0.compute(0.5 * (D0 + D0.transpose()));
    if (llt0.info() != Eigen::Success)
      return Status::failure(StatusCode::kDegenerate, "sliding window: the oldest state is not determined");
    const Mat12 X = llt0.solve(B0);
    Mat12 information = D1;
    information.noalias() -= B0.transpose() * X;
    information = 0.5 * (information + information.transpose());
    Vec12 b = g1;
    b.noalias() -= X.transpose() * g0;
    Eigen::LLT<Mat12>& llt1 = llt_[1 % (k + 1)];
    llt1.compute(information);
    if (llt1.info() != Eigen::Success)
      return Status::failure(StatusCode::kDegenerate,
                             "sliding window: the marginal is not positive definite");
    const Vec12 shift = llt1.solve(b);
    prior_mean_ = applyStateUpdate(next, shift);
    prior_information_ = information;
    for (int i = 0; i + 1 < size_; ++i) {
      states_[static_cast<std::size_t>(i)] = states_[static_cast<std::size_t>(i + 1)];
      shift_[static_cast<std::size_t>(i)] = shift_[static_cast<std::size_t>(i + 1)];
      t_us_[static_cast<std::size_t>(i)] = t_us_[static_cast<std::size_t>(i + 1)];
      block_counts_[static_cast<std::size_t>(i)] = block_counts_[static_cast<std::size_t>(i + 1)];
    }
    head_ = (head_ + 1) % k;
    --size_;
  }
  const auto n = static_cast<std::size_t>(size_);
  states_[n] = initial;
  shift_[n] = 0.0;
  t_us_[n] = t_us;
  ++size_;
  storeBlocks(size_ - 1, blocks, count, dropped);
  return Status::success();
}

bool SlidingWindow::addFrame(int i, const TrackState& state, double shift, Mat12* D, Vec12* g, double* cost,
                             WindowSolution* stats, FrameShift* eliminated) const {
  const ObservationBlock* blocks = blocksOf(i);
  const int count = block_counts_[static_cast<std::size_t>(i)];
  const Pose& T = state.T_C_T;
  // The frame's edge shift is fitted where refinePose fits it: two quad blocks or more.
  int quads = 0;
  for (int b = 0; b < count; ++b) quads += blocks[b].quad && blocks[b].count == 4;
  const bool shifted = quads >= 2;
  if (D != nullptr) *eliminated = FrameShift{};
  double px2 = 0.0;
  for (int b = 0; b < count; ++b) {
    const ObservationBlock& blk = blocks[b];
    BlockSystem A = BlockSystem::Zero();
    double block_px2 = 0.0;
    Eigen::Vector2d grow[4];
    const bool quad_shift = shifted && edgeShiftDirections(blk, grow);
    for (int p = 0; p < blk.count; ++p) {
      const Eigen::Vector3d Rp = T.linear() * blk.p_T[p];
      Eigen::Vector2d px;
      Eigen::Matrix<double, 2, 3> J_p;
      if (!camera_->project(Rp + T.translation(), &px, &J_p)) return false;
      Eigen::Vector2d r = blk.px[p] - px;
      if (quad_shift) {
        r -= shift * grow[p];
        A.block<2, 1>(2 * p, kShiftColumn) = grow[p];
      }
      A.block<2, 1>(2 * p, kResidualColumn) = r;
      block_px2 += r.squaredNorm();
      // d px / d theta = -J_p [Rp]x, whose rows are (Rp x J_p_row)^T.
      A.block<2, 3>(2 * p, 0) = J_p;
      A.block<1, 3>(2 * p, 3) = Rp.cross(J_p.row(0).transpose()).transpose();
      A.block<1, 3>(2 * p + 1, 3) = Rp.cross(J_p.row(1).transpose()).transpose();
    }
    BlockSystem Aw;
    Aw.noalias() = blk.whitening.triangularView<Eigen::Lower>() * A;
    const double d2 = Aw.col(kResidualColumn).squaredNorm();
    const double c = options_.huber_sigmas * std::sqrt(2.0 * blk.count);
    const double d = std::sqrt(d2);
    double weight = 1.0;
    if (d > c) {
      weight = c / d;
      *cost += 2.0 * c * d - c * c;
    } else {
      *cost += d2;
      if (stats != nullptr) {
        ++stats->inlier_blocks;
        stats->points += blk.count;
        px2 += block_px2;
      }
    }
    if (D != nullptr) {
      Eigen::Matrix<double, 7, 8> P;  // [J g]^T [J g r]
      P.noalias() = Aw.leftCols<7>().transpose() * Aw;
      D->topLeftCorner<6, 6>() += weight * P.topLeftCorner<6, 6>();
      g->head<6>() += weight * P.block<6, 1>(0, kResidualColumn);
      if (shifted) {
        eliminated->h += weight * P.block<6, 1>(0, kShiftColumn);
        eliminated->hbb += weight * P(kShiftColumn, kShiftColumn);
        eliminated->gb += weight * P(kShiftColumn, kResidualColumn);
      }
    }
  }
  if (shifted) {
    double unused_information = 0.0, unused_rhs = 0.0;
    addEdgeShiftPrior(options_.edge_shift_prior_px, shift,
                      D != nullptr ? &eliminated->hbb : &unused_information,
                      D != nullptr ? &eliminated->gb : &unused_rhs, cost);
  }
  if (D != nullptr) {
    eliminated->fitted = shifted && eliminated->hbb > 0.0;
    if (eliminated->fitted) {
      // The shift eliminated (Schur complement): the pose rows hold its marginal information.
      D->topLeftCorner<6, 6>().noalias() -= eliminated->h * eliminated->h.transpose() / eliminated->hbb;
      g->head<6>() -= eliminated->h * (eliminated->gb / eliminated->hbb);
    }
  }
  if (stats != nullptr) stats->rms_px = stats->points > 0 ? std::sqrt(px2 / stats->points) : 0.0;
  return true;
}

bool SlidingWindow::buildSystem(const TrackState* states, const double* shifts, bool with_system,
                                double* cost, WindowSolution* stats) {
  const int n = size_;
  *cost = 0.0;
  if (with_system) {
    for (int i = 0; i < n; ++i) {
      D_[static_cast<std::size_t>(i)].setZero();
      B_[static_cast<std::size_t>(i)].setZero();
      g_[static_cast<std::size_t>(i)].setZero();
    }
  }
  Mat12 J;
  const Vec12 ep = priorResidual(states[0], prior_mean_, &J);
  const Vec12 Ie = prior_information_ * ep;
  *cost += ep.dot(Ie);
  if (with_system) {
    D_[0].noalias() += J.transpose() * prior_information_ * J;
    g_[0].noalias() -= J.transpose() * Ie;
  }
  for (int i = 0; i + 1 < n; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const double dt = dtAfter(i);
    Mat12 Ja, Jb;
    const Vec12 e = motionResidual(states[a], states[a + 1], dt, &Ja, &Jb);
    const Mat12 Qi = processInformation(dt, options_.accel_psd, options_.angular_accel_psd);
    const Vec12 Qe = Qi * e;
    *cost += e.dot(Qe);
    if (!with_system) continue;
    const Mat12 QiJa = Qi * Ja;
    const Mat12 QiJb = Qi * Jb;
    D_[a].noalias() += Ja.transpose() * QiJa;
    D_[a + 1].noalias() += Jb.transpose() * QiJb;
    B_[a].noalias() += Ja.transpose() * QiJb;
    g_[a].noalias() -= Ja.transpose() * Qe;
    g_[a + 1].noalias() -= Jb.transpose() * Qe;
  }
  for (int i = 0; i < n; ++i) {
    const auto a = static_cast<std::size_t>(i);
    WindowSolution* frame_stats = (i == n - 1) ? stats : nullptr;
    if (!addFrame(i, states[a], shifts[a], with_system ? &D_[a] : nullptr, with_system ? &g_[a] : nullptr,
                  cost, frame_stats, &frame_shift_[a]))
      return false;
  }
  return std::isfinite(*cost);
}

bool SlidingWindow::solveSystem(double lambda) {
  const int n = size_;
  for (int i = 0; i < n; ++i) {
    const auto a = static_cast<std::size_t>(i);
    Mat12 S = D_[a];
    S.diagonal() *= 1.0 + lambda;
    y_[a] = g_[a];
    if (i > 0) {
      const Mat12 X = llt_[a - 1].solve(B_[a - 1]);  // S_{i-1}^-1 B_{i-1}
      S.noalias() -= B_[a - 1].transpose() * X;
      y_[a].noalias() -= X.transpose() * y_[a - 1];
    }
    llt_[a].compute(0.5 * (S + S.transpose()));
    if (llt_[a].info() != Eigen::Success) return false;
  }
  for (int i = n - 1; i >= 0; --i) {
    const auto a = static_cast<std::size_t>(i);
    Vec12 rhs = y_[a];
    if (i + 1 < n) rhs.noalias() -= B_[a] * delta_[a + 1];
    delta_[a] = llt_[a].solve(rhs);
    if (!delta_[a].allFinite()) return false;
  }
  return true;
}

Status SlidingWindow::solve(int max_iterations, WindowSolution* solution) {
  *solution = WindowSolution{};
  if (size_ == 0) return Status::failure(StatusCode::kInvalidArgument, "sliding window: empty");
  const auto n = static_cast<std::size_t>(size_);
  double cost = 0.0;
  if (!buildSystem(states_.get(), shift_.get(), true, &cost, nullptr))
    return Status::failure(StatusCode::kDegenerate, "sliding window: a point is behind the camera");
  double lambda = 1e-6;
  int it = 0;
  while (it < max_iterations) {
    if (!solveSystem(lambda)) {
      lambda *= 10.0;
      if (lambda > 1e8) break;
      continue;
    }
    ++it;
    double step = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      trial_[i] = applyStateUpdate(states_[i], delta_[i]);
      step = std::max(step, delta_[i].cwiseAbs().maxCoeff());
      // The eliminated shift's step, by back substitution.
      const FrameShift& fs = frame_shift_[i];
      const double shift_step = fs.fitted ? (fs.gb - fs.h.dot(delta_[i].head<6>())) / fs.hbb : 0.0;
      trial_shift_[i] = shift_[i] + shift_step;
      step = std::max(step, std::abs(shift_step));
    }
    double cost_try = 0.0;
    const bool ok = buildSystem(trial_.get(), trial_shift_.get(), false, &cost_try, nullptr);
    if (ok && cost_try <= cost) {
      for (std::size_t i = 0; i < n; ++i) {
        states_[i] = trial_[i];
        shift_[i] = trial_shift_[i];
      }
      const bool settled = cost - cost_try <= 1e-12 * cost || step < 1e-12;
      cost = cost_try;
      lambda = std::max(lambda * 0.1, 1e-12);
      if (settled) break;
      if (!buildSystem(states_.get(), shift_.get(), true, &cost, nullptr)) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;  // no step lowers the cost: at the minimum to numerical precision
    }
  }
  // The newest state's marginal: the last Schur complement of the undamped system at the solution.
  WindowSolution stats;
  if (!buildSystem(states_.get(), shift_.get(), true, &cost, &stats) || !solveSystem(0.0))
    return Status::failure(StatusCode::kDegenerate, "sliding window: the newest state is not determined");
  newest_cov_ = llt_[n - 1].solve(Mat12::Identity());
  newest_cov_ = 0.5 * (newest_cov_ + newest_cov_.transpose());
  if (!newest_cov_.allFinite())
    return Status::failure(StatusCode::kDegenerate, "sliding window: singular normal matrix");
  stats.iterations = it;
  *solution = stats;
  return Status::success();
}

}  // namespace fidpose
