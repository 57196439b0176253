// mgtool devices: the supported controllers attached now.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "core/devices/hidapi_transport.h"

namespace mgtool {
namespace {

const char* bus_name(mg::HidBus b) {
  return b == mg::HidBus::usb ? "usb" : b == mg::HidBus::bluetooth ? "bluetooth" : "unknown";
}

}  // namespace

Action add_devices_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand(
      "devices", "List the attached controllers (Wii Remote, Joy-Con, Pro Controller, DualShock 4, DualSense)");
  c->add_flag("--json", *json, "print JSON");
  return [json]() {
    const auto found = mg::enumerate_controllers();
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : found)
      list.push_back({{"kind", mg::controller_id(d.kind)},
                      {"name", mg::controller_name(d.kind)},
                      {"vendor_id", fmt::format("{:04x}", d.vendor_id)},
                      {"product_id", fmt::format("{:04x}", d.product_id)},
                      {"bus", bus_name(d.bus)},
                      {"serial", d.serial},
                      {"product", d.product},
                      {"path", d.path}});
    if (*json) {
      fmt::print("{}\n", nlohmann::json{{"controllers", list}}.dump(2));
    } else if (found.empty()) {
      fmt::print(
          "no controllers attached (looked for Wii Remotes, Joy-Con, Pro Controllers, DualShock 4 and DualSense pads "
          "over USB and Bluetooth; a paired Bluetooth pad shows once it is connected)\n");
    } else {
      for (const auto& d : found)
        fmt::print("{:<16} {:04x}:{:04x} {:<9} {:<18} {}\n", mg::controller_name(d.kind), d.vendor_id, d.product_id,
                   bus_name(d.bus), d.serial.empty() ? "-" : d.serial, d.path);
    }
    return 0;
  };
}

}  // namespace mgtool
