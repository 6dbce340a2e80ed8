#pragma once
/// @file
/// What the HIL bench steps: one drone's airframe, either the in-process flight
/// model or an emulator behind its ARSDK3 link.

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/onboard/arsdk_codec.hpp"

#include <opencv2/core/mat.hpp>

namespace cinemesh::hil {

/// Ground truth of one emulated drone.
struct BebopState {
  arsdk::FlyingState flying_state = arsdk::FlyingState::Landed;
  Vec3 position = Vec3::Zero();  ///< ENU [m], z above the ground.
  Vec3 velocity = Vec3::Zero();  ///< ENU [m/s].
  double forward_tilt = 0.0;     ///< Nose-down tilt [rad] (positive accelerates forward).
  double right_tilt = 0.0;       ///< Right-down tilt [rad] (positive accelerates right).
  double yaw = 0.0;              ///< ENU heading [rad].
  double camera_tilt = 0.0;      ///< Gimbal tilt [rad], [-83, 17] deg, positive up.
  double camera_pan = 0.0;       ///< Gimbal pan [rad], [-35, 35] deg, positive right.
  double battery = 100.0;        ///< [%].
};

/// One drone as the bench steps and judges it.
class Airframe {
 public:
  virtual ~Airframe() = default;
  /// Advances to @p time by @p dt seconds.
  virtual void step(double time, double dt) = 0;
  virtual BebopState state() const = 0;
  /// Motors off after a collision.
  virtual void crash() = 0;
  /// The camera's newest image (8-bit BGR), for the drone to stream to its controller;
  /// an airframe flown in process has nobody to send it to.
  virtual void camera_frame(const cv::Mat& /*bgr*/) {}
};

}  // namespace cinemesh::hil
