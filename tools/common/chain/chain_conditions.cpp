// SPDX-License-Identifier: Apache-2.0
#include "tools/common/chain/chain_trials.hpp"

namespace fidpose::tools {

std::vector<ChainCondition> chainConditions() {
  std::vector<ChainCondition> out;
  out.push_back(baseCondition("gaussian psf 0.6 px before sampling"));
  {
    auto c = baseCondition("gaussian blur 0.8 px after sampling");
    c.optics.gauss_sigma_px = 0.25;
    c.dev.digital_blur_sigma_px = 0.8;
    out.push_back(c);
  }
  {
    auto c = baseCondition("defocus disc radius 1.2 px");
    c.optics.gauss_sigma_px = 0.3;
    c.optics.defocus_radius_px = 1.2;
    out.push_back(c);
  }
  {
    auto c = baseCondition("core 0.5 px + 15 % halo of 4 px");
    c.optics.gauss_sigma_px = 0.5;
    c.optics.halo_fraction = 0.15;
    c.optics.halo_sigma_px = 4.0;
    out.push_back(c);
  }
  {
    auto c = baseCondition("motion blur 2.5 px");
    c.optics.gauss_sigma_px = 0.4;
    c.optics.motion_px = 2.5;
    out.push_back(c);
  }
  {
    auto c = baseCondition("unsharp mask 1.0 at 1 px");
    c.dev.sharpen_amount = 1.0;
    out.push_back(c);
  }
  {
    auto c = baseCondition("bilateral denoise, noise 4");
    c.dev.read_noise_grey = 4.0;
    c.dev.denoise_strength = 12.0;
    out.push_back(c);
  }
  {
    auto c = baseCondition("bayer mosaic + demosaic");
    c.dev.bayer = true;
    out.push_back(c);
  }
  for (int q : {95, 90, 75}) {
    auto c = baseCondition("jpeg quality " + std::to_string(q));
    c.dev.jpeg_quality = q;
    out.push_back(c);
  }
  {
    auto c = baseCondition("tone curve gamma 2.2, undeclared");
    c.dev.gamma = 2.2;
    out.push_back(c);
    c.name = "tone curve gamma 2.2, declared";
    c.detector_gamma = 2.2;
    out.push_back(c);
  }
  {
    auto c = baseCondition("low light, contrast 30, photon noise");
    c.dev.white_grey = 34.0;
    c.dev.black_grey = 4.0;
    c.dev.read_noise_grey = 1.0;
    c.dev.electrons_per_grey = 2.0;
    out.push_back(c);
  }
  {
    auto c = baseCondition("vignetting 50 % at the corners");
    c.dev.vignetting = 0.5;
    out.push_back(c);
  }
  {
    auto c = baseCondition("lens distortion k1 -0.22");
    c.distorted = true;
    out.push_back(c);
  }
  {
    auto c = baseCondition("camera isp: bayer, denoise, sharpen, gamma, jpeg 85");
    c.dev.bayer = true;
    c.dev.read_noise_grey = 3.0;
    c.dev.gamma = 2.2;
    c.dev.denoise_strength = 10.0;
    c.dev.sharpen_amount = 0.7;
    c.dev.jpeg_quality = 85;
    c.detector_gamma = 2.2;
    out.push_back(c);
  }
  return out;
}

std::uint64_t chainCellSeed(const std::string& condition, bool board) {
  std::uint64_t seed = 1469598103934665603ULL;
  for (const char ch : condition + (board ? "/board" : "/single")) {
    seed = (seed ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  }
  return seed % 1000000007ULL;
}

}  // namespace fidpose::tools
