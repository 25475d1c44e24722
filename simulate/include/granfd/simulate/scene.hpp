#pragma once
// A scene: everything that fixes a run, read from one TOML file (docs/scenes.md). Every key is
// validated; unknown keys are errors naming the file, key, value and allowed range.
// Reduced units: σ = 1 (the diameter of species 1 by convention), m_1 = 1, k_B = 1.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "granfd/formats/fields.hpp"
#include "granfd/core/vocabulary.hpp"

namespace granfd {

// Method and ThermostatKind, with their names: granfd/core/vocabulary.hpp.

struct SpeciesSpec {
  std::string name;
  std::size_t count = 0;  ///< N_s
  double mass = 1.0;      ///< m_s
  double diameter = 1.0;  ///< σ_s; 0 makes the species point-like (no collisions), for validation
  bool coupled = true;    ///< driven by the thermostat (false: the thermometer case)
  /// Test particles (the tracer limit of the Boltzmann–Lorentz equation): they collide with the
  /// other species' particles, which do not feel it, and never with each other, so that N_s of
  /// them are N_s independent single tracers at infinite dilution. DSMC only; they do not count
  /// in the density n (nor φ) the box is derived from.
  bool test_particles = false;
};

struct ThermostatSpec {
  ThermostatKind kind = ThermostatKind::white_noise;
  double xi0_squared = 1.0;          ///< ξ0², white noise
  double zeta = 0.0;                 ///< ζ, white noise (0: pure random kicks)
  double temperature = 1.0;          ///< T_b, heat bath
  double gamma = 1.0;                ///< γ, heat bath
  bool remove_com_velocity = false;  ///< subtract the centre-of-mass velocity after each step
};

struct DragSpec {
  bool enabled = false;
  double amplitude = 0.0;           ///< ξ: force ξ e_x · γ_i on each tagged particle
  std::vector<std::size_t> tagged;  ///< tagged particles per species (count), in species order
  double segment = 0.0;             ///< duration of one segment (fresh signs each); 0 = one segment
};

struct KickSpec {
  bool enabled = false;
  double amplitude = 0.0;  ///< ξ: v_y,i += γ_i ξ cos(k_x x_i) / m_i
  int mode = 1;            ///< n_k, k_x = 2π n_k / L_x
  double interval = 0.0;   ///< time between kicks; the first at t = interval / 2 of production
};

/// Event-driven MD options ([edmd]).
struct EdmdSpec {
  double tc =
      0.0;  ///< TC model (Luding & McNamara 1998): α = 1 for a particle within t_c of its last collision; 0 = off
  double max_collision_rate =
      0.0;  ///< collisions per particle per unit time above which the run stops (inelastic collapse); 0 = automatic
  double check_interval = 0.0;  ///< time between full overlap checks; 0 = at every output frame
};

struct Measurements {
  bool temperature = false;
  bool msd = false;
  bool mobility = false;
  bool response = false;
  /// χ_s from the Malliavin weights of the unperturbed run (driving.hpp): no drag needed.
  bool zero_field_mobility = false;
};

struct Scene {
  std::filesystem::path source;  ///< file it came from ("" for text)
  std::string text;              ///< the TOML text, stored in the output file
  Method method = Method::dsmc_homogeneous;
  int dimension = 2;
  std::vector<SpeciesSpec> species;
  std::vector<std::vector<double>> alpha;  ///< α_rs, symmetric, in [0, 1]
  double box = 0.0;                        ///< L (square / cubic box), derived from φ or n if given so
  ThermostatSpec thermostat;
  double dt = 0.01;                   ///< time step (DSMC) or thermostat kick interval (MD)
  double equilibration = 0.0;         ///< time run before production starts (nothing written)
  double production = 1.0;            ///< time written
  double output_interval = 0.1;       ///< time between frames
  double observables_interval = 0.1;  ///< time between /observables samples
  int deflate = 0;                    ///< [output] compression: 0 none, 1–9 shuffle + deflate level
  /// [output] particles: the species whose particles are written frame by frame, in species
  /// order; empty = all. The others appear in the file only through /observables.
  std::vector<std::size_t> written_species;
  double initial_temperature = 1.0;
  std::filesystem::path initial_state;  ///< a trajectory whose last frame starts the run ("" = random)
  double cell_size = 0.0;               ///< dsmc-cells: cell side (0 = automatic, the mean free path)
  /// dsmc-cells: a candidate pair whose last collisions were with each other is replaced by
  /// another pair of its cell when the cell has one (Bird's no-repeat rule; dsmc.hpp).
  bool avoid_repeat_collisions = false;
  Measurements measurements;
  DragSpec drag;
  KickSpec kick;
  EdmdSpec edmd;
  std::uint64_t seed = 1;
  std::size_t realizations = 1;

  /// N, test particles included (the rows of the state).
  [[nodiscard]] std::size_t n_particles() const;
  [[nodiscard]] double volume() const;
  /// n = N / V, over the species that are not test particles
  [[nodiscard]] double number_density() const;
  /// φ = Σ_s N_s v_d(σ_s/2) / V, over the species that are not test particles
  [[nodiscard]] double packing_fraction() const;
  [[nodiscard]] const char* method_name() const;
  [[nodiscard]] std::string thermostat_description() const;
};

/// The per-frame fields a scene's measurements need (temperature: velocity; msd, mobility:
/// position + image; zero-field mobility: position + image + Malliavin weights; response:
/// position + velocity).
[[nodiscard]] FieldSet fields_needed(const Measurements& m);

/// Whether anything in a run of `scene` reads the positions: every engine but homogeneous DSMC
/// (its collisions ignore them), a measurement that writes them, or the staggered kick
/// (cos k_x x). When not, homogeneous DSMC does not stream them (Driving::stream_positions).
[[nodiscard]] bool positions_needed(const Scene& scene);

/// Reads and validates a scene file. Throws InputError "file: [table] key = value …".
/// Reads a scene file. `overrides` ("time.dt=0.1", "seed=7", "species.1.mass=5.0": a dotted key,
/// array elements by index, and a TOML value) are applied before the scene is checked, as
/// `granfd simulate --set` does; the scene text kept (and written to the output) is then the
/// overridden scene as toml11 writes it, headed by a comment naming the file and the overrides.
[[nodiscard]] Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
/// Same, from text; `name` appears in messages.
[[nodiscard]] Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace granfd
