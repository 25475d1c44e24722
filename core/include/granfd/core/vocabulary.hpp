#pragma once
// The names scenes and files share, one table per vocabulary: the scene parser reads them, the
// simulator writes them (/parameters/granfd method, physics), and the analysis reads them back
// through the same table (kinetic theory), so that a name is spelled in one place only.
#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace granfd {

/// The engine of a run.
enum class Method { dsmc_homogeneous, dsmc_cells, edmd };

/// The driving of a run.
enum class ThermostatKind {
  none,         ///< no driving (free cooling)
  white_noise,  ///< the paper's m dv/dt = F + m R − ζ v, ⟨R_a(t) R_b(t')⟩ = ξ0² δ_ab δ(t − t')
  heat_bath,    ///< m dv = −γ v dt + sqrt(2 γ T_b) dW: equilibrium at T_b without collisions
};

inline constexpr std::array<std::pair<Method, std::string_view>, 3> method_names{
    {{Method::dsmc_homogeneous, "dsmc-homogeneous"}, {Method::dsmc_cells, "dsmc-cells"}, {Method::edmd, "edmd"}}};
inline constexpr std::array<std::pair<ThermostatKind, std::string_view>, 3> thermostat_names{
    {{ThermostatKind::white_noise, "white-noise"}, {ThermostatKind::heat_bath, "heat-bath"},
     {ThermostatKind::none, "none"}}};

/// "dsmc-homogeneous", "dsmc-cells", "edmd"; "white-noise", "heat-bath", "none".
template <class Kind, std::size_t N>
[[nodiscard]] constexpr std::string_view name_of(Kind kind, const std::array<std::pair<Kind, std::string_view>, N>& table) {
  for (const auto& [k, name] : table)
    if (k == kind) return name;
  return {};
}
[[nodiscard]] constexpr std::string_view name_of(Method m) { return name_of(m, method_names); }
[[nodiscard]] constexpr std::string_view name_of(ThermostatKind t) { return name_of(t, thermostat_names); }

/// The kind a name stands for; nullopt for a name the table does not hold.
template <class Kind, std::size_t N>
[[nodiscard]] constexpr std::optional<Kind> kind_named(std::string_view name,
                                                       const std::array<std::pair<Kind, std::string_view>, N>& table) {
  for (const auto& [k, n] : table)
    if (n == name) return k;
  return std::nullopt;
}

}  // namespace granfd
