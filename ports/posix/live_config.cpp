#include "ports/posix/live_config.hpp"

#include <yaml-cpp/yaml.h>

#include "core/gnss/sat_id.hpp"
#include "ports/posix/file_port.hpp"
#include "ports/posix/pcap_replay_port.hpp"
#include "ports/posix/serial_port.hpp"
#include "ports/posix/udp_socket.hpp"

namespace skyray::ports {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Ctx {
  std::string file;
  std::string* error;
  bool fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    const long line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    *error = file + ": line " + std::to_string(line) + ": " + key + ": " + what;
    return false;
  }
};

bool get_text(const Ctx& c, const YAML::Node& map, const std::string& section, const char* key, std::string* out) {
  const YAML::Node n = map[key];
  if (!n) return true;
  if (!n.IsScalar() || n.Scalar().empty()) return c.fail(n, section + "." + key, "expected a non-empty text value");
  *out = n.Scalar();
  return true;
}

bool get_number(const Ctx& c, const YAML::Node& map, const std::string& section, const char* key, double lo, double hi,
                double* out) {
  const YAML::Node n = map[key];
  if (!n) return true;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !(v >= lo && v <= hi))
    return c.fail(n, section + "." + key, "expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  *out = v;
  return true;
}

bool parse_port(const Ctx& c, const YAML::Node& root, const char* section, bool required, bool output, PortSpec* spec) {
  const YAML::Node n = root[section];
  if (!n) {
    if (required) return c.fail(root, section, "missing section");
    return true;
  }
  if (!n.IsMap()) return c.fail(n, section, "expected a mapping");
  std::string kind;
  if (!get_text(c, n, section, "port", &kind)) return false;
  const std::string s = section;
  if (kind == "serial") {
    spec->kind = PortSpec::Kind::kSerial;
    double baud = 115200;
    if (!get_text(c, n, s, "device", &spec->device) || !get_number(c, n, s, "baud", 1, 4000000, &baud)) return false;
    spec->baud = static_cast<int>(baud);
    if (spec->device.empty()) return c.fail(n, s + ".device", "serial port needs a device");
    if (serial_speed_constant(spec->baud) == 0) return c.fail(n["baud"], s + ".baud", "unsupported baud rate");
  } else if (kind == "udp") {
    spec->kind = PortSpec::Kind::kUdp;
    const char* key = output ? "destination" : "bind";
    std::string* dst = output ? &spec->destination : &spec->bind;
    if (!get_text(c, n, s, key, dst)) return false;
    std::uint32_t a = 0;
    std::uint16_t p = 0;
    if (!parse_ipv4_endpoint(*dst, &a, &p)) return c.fail(n, s + "." + key, "expected a.b.c.d:port");
  } else if (kind == "file" || (kind == "pcap" && !output)) {
    spec->kind = kind == "file" ? PortSpec::Kind::kFile : PortSpec::Kind::kPcap;
    if (!get_text(c, n, s, "path", &spec->path)) return false;
    if (spec->path.empty()) return c.fail(n, s + ".path", "needs a path");
    const YAML::Node rt = n["realtime"];
    if (rt && !YAML::convert<bool>::decode(rt, spec->realtime)) return c.fail(rt, s + ".realtime", "expected true/false");
  } else {
    return c.fail(n, s + ".port", output ? "expected serial, udp or file" : "expected serial, udp, file or pcap");
  }
  return true;
}

}  // namespace

bool load_live_config(const std::string& path, LiveConfig* out, std::string* error) {
  Ctx c{path, error};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    *error = path + ": cannot open";
    return false;
  } catch (const YAML::Exception& e) {
    *error = path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root.IsMap()) return c.fail(root, "(top)", "live.yaml must be a mapping");
  LiveConfig cfg;
  if (!parse_port(c, root, "gnss", true, false, &cfg.gnss) || !parse_port(c, root, "nmea", true, true, &cfg.nmea) ||
      !parse_port(c, root, "lidar", false, false, &cfg.lidar) || !parse_port(c, root, "imu", false, false, &cfg.imu))
    return false;
  if (cfg.gnss.kind == PortSpec::Kind::kPcap) return c.fail(root["gnss"], "gnss.port", "UBX input is serial, udp or file");
  if (cfg.imu.kind == PortSpec::Kind::kPcap || cfg.imu.kind == PortSpec::Kind::kUdp)
    return c.fail(root["imu"], "imu.port", "Xsens input is serial or file");
  if (const YAML::Node t = root["nmea"]["talker"]) {
    if (!t.IsScalar() || t.Scalar().size() != 2) return c.fail(t, "nmea.talker", "expected two letters (GP, GN)");
    cfg.talker = t.Scalar();
  }
  if (const YAML::Node spp = root["spp"]) {
    if (!spp.IsMap()) return c.fail(spp, "spp", "expected a mapping");
    std::string systems, weighting;
    double mask_deg = 15.0;
    if (!get_text(c, spp, "spp", "systems", &systems) || !get_text(c, spp, "spp", "weighting", &weighting) ||
        !get_number(c, spp, "spp", "mask_deg", 0.0, 90.0, &mask_deg))
      return false;
    cfg.spp.elevation_mask_rad = mask_deg * kPi / 180.0;
    if (!systems.empty()) {
      SystemMask mask = 0;
      for (char ch : systems) {
        if (ch == ',' || ch == ' ') continue;
        const GnssSystem sys = system_from_letter(ch);
        if (sys == GnssSystem::kNone) return c.fail(spp["systems"], "spp.systems", "letters from G,R,E,C,J");
        mask = static_cast<SystemMask>(mask | system_bit(sys));
      }
      cfg.spp.systems = mask;
    }
    if (weighting == "gogps") cfg.spp.weighting = WeightingMode::kGoGps;
    else if (!weighting.empty() && weighting != "rtklib") return c.fail(spp["weighting"], "spp.weighting", "rtklib or gogps");
  }
  *out = cfg;
  return true;
}

std::unique_ptr<BytePort> open_port(const PortSpec& spec, bool write_side, std::string* error) {
  switch (spec.kind) {
    case PortSpec::Kind::kSerial: {
      auto p = std::make_unique<SerialPort>(SerialConfig{spec.device, spec.baud, 500});
      if (!p->open()) {
        *error = p->error();
        return nullptr;
      }
      return p;
    }
    case PortSpec::Kind::kUdp: {
      UdpConfig u;
      if (write_side) {
        u.bind_address.clear();
        u.destination = spec.destination;
      } else {
        std::uint32_t a = 0;
        std::uint16_t port = 0;
        parse_ipv4_endpoint(spec.bind, &a, &port);
        u.bind_address = spec.bind.substr(0, spec.bind.rfind(':'));
        u.bind_port = port;
      }
      auto p = std::make_unique<UdpSocket>(u);
      if (!p->open()) {
        *error = p->error();
        return nullptr;
      }
      return p;
    }
    case PortSpec::Kind::kFile: {
      auto p = std::make_unique<FilePort>(spec.path, write_side ? FilePort::Mode::kWrite : FilePort::Mode::kRead);
      if (!p->open()) {
        *error = p->error();
        return nullptr;
      }
      return p;
    }
    case PortSpec::Kind::kPcap: {
      PcapReplayConfig pc{spec.path, 0, spec.realtime ? PcapReplayConfig::Pacing::kRealTime : PcapReplayConfig::Pacing::kFast};
      auto p = std::make_unique<PcapReplayPort>(pc);
      if (!p->open()) {
        *error = p->error();
        return nullptr;
      }
      return p;
    }
    case PortSpec::Kind::kNone: break;
  }
  *error = "no port configured";
  return nullptr;
}

}  // namespace skyray::ports
