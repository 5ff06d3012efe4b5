// Grey-body radiative exchange as radiosity. A grey, diffuse, opaque
// surface of emissivity eps at temperature T emits eps sigma T^4 and
// reflects 1 - eps of what it receives (Kirchhoff), so the radiosity solve
// with those materials is the grey-body exchange; a patch's net radiative
// flux (W/m^2, positive leaving the surface) is then
//     q = B - H = E - eps H = eps (sigma T^4 - H).
#pragma once

#include <cmath>
#include <string>

namespace hemirad {

/// The Stefan-Boltzmann constant, W m^-2 K^-4 (CODATA 2018, exact in SI).
inline constexpr double kStefanBoltzmann = 5.670374419e-8;

/// Why a temperature (K) cannot be used; empty when it can.
inline std::string temperatureError(double kelvin) {
  if (!std::isfinite(kelvin) || kelvin < 0.0) return "must be a finite temperature >= 0 K";
  return {};
}

/// Why an emissivity cannot be used; empty when it can (in (0, 1]).
inline std::string emissivityError(double emissivity) {
  if (!(emissivity > 0.0 && emissivity <= 1.0)) return "must be in (0, 1]";
  return {};
}

/// The emitted exitance of a grey body, W/m^2.
inline double greyBodyEmission(double kelvin, double emissivity) {
  const double t2 = kelvin * kelvin;
  return emissivity * kStefanBoltzmann * t2 * t2;
}

/// Its diffuse reflectance.
inline double greyBodyReflectance(double emissivity) { return 1.0 - emissivity; }

}  // namespace hemirad
