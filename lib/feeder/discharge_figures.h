// The figures a loss-in-weight feeder is specified by, read off a run's
// discharge record: how steady the flow is over a blade pass and over a
// revolution, its spectrum, how full the screw runs, and the drive energy
// per kilogram conveyed (docs/feeder.md, "What a designer reads off").
#pragma once

#include <vector>

namespace screwdem {

/// What the figures need to know about the screw and the drive.
struct DischargeContext {
  double rpm = 0;                ///< rev/min
  int flights = 1;               ///< blade starts: blade passes per revolution
  double swept_throughput = 0;   ///< particles/s the screw could carry (0: unknown)
  double mean_drive_power = 0;   ///< W over the judged period (0: not measured)
};

/// The figures over the judged period [from, to) (s).
struct DischargeFigures {
  double from = 0, to = 0;               ///< s
  double blade_pass_period = 0;          ///< s, 60 / (rpm flights)
  double blade_pass_frequency = 0;       ///< Hz
  double mean_rate = 0;                  ///< particles/s
  double mean_mass_flow = 0;             ///< kg/s
  /// standard deviation over mean of the flowrate in consecutive windows of
  /// one blade pass and of one revolution (the same for one flight); -1
  /// when fewer than two whole windows fit
  double cv_blade_pass = -1, cv_revolution = -1;
  double volumetric_efficiency = -1;     ///< mean rate / swept throughput (-1: unknown)
  double specific_drive_energy = -1;     ///< J/kg: mean drive power / mass flow (-1: unknown)
  /// one-sided amplitude spectrum of the discharge rate: frequency (Hz) and
  /// amplitude (particles/s) of each harmonic, mean removed
  std::vector<double> frequency, amplitude;
  double peak_frequency = 0;             ///< Hz, the largest amplitude
};

/// `times` (s) and `masses` (kg) of the discharged particles, any order.
/// The spectrum bins the record in bins of a twentieth of a blade pass.
DischargeFigures discharge_figures(const std::vector<double>& times,
                                   const std::vector<double>& masses, double from, double to,
                                   const DischargeContext& context);

/// Coefficient of variation of the counts in consecutive windows of
/// `window` s over [from, to) (rates per window): -1 when fewer than two fit.
double windowed_cv(const std::vector<double>& times, double from, double to, double window);

}  // namespace screwdem
