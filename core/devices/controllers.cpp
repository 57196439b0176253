#include "core/devices/controllers.h"

namespace mg {

std::optional<ControllerKind> controller_kind(std::uint16_t vendor, std::uint16_t product) {
  if (vendor == 0x057e) {
    switch (product) {
      case 0x0306:
        return ControllerKind::wii_remote;
      case 0x0330:
        return ControllerKind::wii_remote_plus;
      case 0x2006:
        return ControllerKind::joycon_left;
      case 0x2007:
        return ControllerKind::joycon_right;
      case 0x2009:
        return ControllerKind::pro_controller;
      default:
        return std::nullopt;
    }
  }
  if (vendor == 0x054c) {
    switch (product) {
      case 0x05c4:
      case 0x09cc:
      case 0x0ba0:
        return ControllerKind::dualshock4;  // first and second model, and the USB dongle
      case 0x0ce6:
        return ControllerKind::dualsense;
      case 0x0df2:
        return ControllerKind::dualsense_edge;
      default:
        return std::nullopt;
    }
  }
  return std::nullopt;
}

std::string_view controller_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::wii_remote:
      return "Wii Remote";
    case ControllerKind::wii_remote_plus:
      return "Wii Remote Plus";
    case ControllerKind::joycon_left:
      return "Joy-Con (L)";
    case ControllerKind::joycon_right:
      return "Joy-Con (R)";
    case ControllerKind::pro_controller:
      return "Pro Controller";
    case ControllerKind::dualshock4:
      return "DualShock 4";
    case ControllerKind::dualsense:
      return "DualSense";
    case ControllerKind::dualsense_edge:
      return "DualSense Edge";
  }
  return "controller";
}

std::string_view controller_id(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::wii_remote:
      return "wii-remote";
    case ControllerKind::wii_remote_plus:
      return "wii-remote-plus";
    case ControllerKind::joycon_left:
      return "joycon-left";
    case ControllerKind::joycon_right:
      return "joycon-right";
    case ControllerKind::pro_controller:
      return "pro-controller";
    case ControllerKind::dualshock4:
      return "dualshock4";
    case ControllerKind::dualsense:
      return "dualsense";
    case ControllerKind::dualsense_edge:
      return "dualsense-edge";
  }
  return "controller";
}

}  // namespace mg
