#pragma once
// The controllers the live mode supports, told by their USB / Bluetooth vendor and product ids
// (the same over both buses): Nintendo 0x057e, Sony 0x054c.
#include <cstdint>
#include <optional>
#include <string_view>

namespace mg {

enum class ControllerKind {
  wii_remote,
  wii_remote_plus,
  joycon_left,
  joycon_right,
  pro_controller,
  dualshock4,
  dualsense,
  dualsense_edge
};

std::optional<ControllerKind> controller_kind(std::uint16_t vendor_id, std::uint16_t product_id);
/// "Wii Remote", "Joy-Con (L)", "DualShock 4", ...
std::string_view controller_name(ControllerKind kind);
/// "wii-remote", "joycon-left", ... (stable, for JSON and command lines)
std::string_view controller_id(ControllerKind kind);

}  // namespace mg
