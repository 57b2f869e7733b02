#include <afford/hal/ft/board_sim.hpp>

#include <cmath>
#include <thread>

#include <afford/core/yaml_checks.hpp>

namespace afford::hal::ft {
namespace {

ForceUnit force_unit_named(const std::string& file, const YAML::Node& n) {
  const auto s = yaml::str<ConfigError>(file, n, "force_unit");
  for (uint8_t c = 1; c <= 6; ++c)
    if (s == to_string(static_cast<ForceUnit>(c))) return static_cast<ForceUnit>(c);
  yaml::fail<ConfigError>(file, n, "force_unit must be one of lbf, N, klbf, kN, kgf, gf");
}

TorqueUnit torque_unit_named(const std::string& file, const YAML::Node& n) {
  const auto s = yaml::str<ConfigError>(file, n, "torque_unit");
  for (uint8_t c = 1; c <= 6; ++c)
    if (s == to_string(static_cast<TorqueUnit>(c))) return static_cast<TorqueUnit>(c);
  yaml::fail<ConfigError>(file, n,
                          "torque_unit must be one of lbf-in, lbf-ft, N-m, N-mm, kgf-cm, kN-m");
}

int32_t positive_int(const std::string& file, const YAML::Node& n, const std::string& what) {
  const double v = yaml::number<ConfigError>(file, n, what);
  if (v < 1 || v > 2147483647.0 || v != std::floor(v))
    yaml::fail<ConfigError>(file, n, what + " must be a positive 32-bit integer");
  return static_cast<int32_t>(v);
}

}  // namespace

BoardConfig BoardConfig::load(const std::string& path) {
  const auto root =
      yaml::parse_text<ConfigError>(yaml::read_text<ConfigError>(path, "board file"), path);
  yaml::check_keys<ConfigError>(
      path, root, {"base_id", "serial", "firmware", "status", "calibrations"}, "the board file");
  BoardConfig c;
  c.calibrations.clear();
  if (root["base_id"]) {
    const double b = yaml::number<ConfigError>(path, root["base_id"], "base_id");
    if (b < 0 || b > kMaxBaseId || b != std::floor(b))
      yaml::fail<ConfigError>(path, root["base_id"], "base_id must be an integer 0..127");
    c.base_id = static_cast<uint8_t>(b);
  }
  if (root["serial"]) {
    c.serial = yaml::str<ConfigError>(path, root["serial"], "serial");
    if (c.serial.size() > 8)
      yaml::fail<ConfigError>(path, root["serial"], "serial has at most 8 characters");
  }
  if (const auto fw = root["firmware"]) {
    if (!fw.IsSequence() || fw.size() != 3)
      yaml::fail<ConfigError>(path, fw, "firmware must be [major, minor, build]");
    c.firmware.major =
        static_cast<uint8_t>(yaml::number<ConfigError>(path, fw[0], "firmware major"));
    c.firmware.minor =
        static_cast<uint8_t>(yaml::number<ConfigError>(path, fw[1], "firmware minor"));
    c.firmware.build =
        static_cast<uint16_t>(yaml::number<ConfigError>(path, fw[2], "firmware build"));
  }
  if (root["status"])
    c.status = static_cast<uint16_t>(yaml::number<ConfigError>(path, root["status"], "status"));
  const auto cals = root["calibrations"];
  if (!cals || !cals.IsSequence() || cals.size() == 0 || cals.size() > kMaxCalibrations)
    yaml::fail<ConfigError>(path, cals ? cals : root,
                            "calibrations must be a list of 1 to 16 calibrations");
  for (const auto& n : cals) {
    yaml::check_keys<ConfigError>(
        path, n, {"matrix", "counts_per_force", "counts_per_torque", "force_unit", "torque_unit"},
        "a calibration");
    Calibration k;
    const auto m = n["matrix"];
    if (!m || !m.IsSequence() || m.size() != 6)
      yaml::fail<ConfigError>(path, m ? m : n, "matrix must be 6 rows of 6 numbers");
    for (int i = 0; i < 6; ++i) {
      if (!m[i].IsSequence() || m[i].size() != 6)
        yaml::fail<ConfigError>(path, m[i], fmt::format("matrix row {} must have 6 numbers", i));
      for (int j = 0; j < 6; ++j)
        k.matrix(i, j) =
            static_cast<float>(yaml::number<ConfigError>(path, m[i][j], "a matrix element"));
    }
    k.counts_per_force = positive_int(path, n["counts_per_force"], "counts_per_force");
    k.counts_per_torque = positive_int(path, n["counts_per_torque"], "counts_per_torque");
    k.force_unit = force_unit_named(path, n["force_unit"]);
    k.torque_unit = torque_unit_named(path, n["torque_unit"]);
    try {
      k.check();
    } catch (const std::invalid_argument& e) {
      yaml::fail<ConfigError>(path, n, e.what());
    }
    c.calibrations.push_back(k);
  }
  return c;
}

BoardSim::BoardSim(BoardConfig config) : config_(std::move(config)) {
  if (config_.calibrations.empty()) throw ConfigError("a board needs at least one calibration");
  for (const auto& c : config_.calibrations) c.check();
}

std::vector<can::Frame> BoardSim::answer(const can::Frame& request, const Vector6& w) {
  const auto r = decode_request(config_.base_id, request);
  if (const auto* e = std::get_if<DecodeError>(&r)) {
    if (*e == DecodeError::foreign)
      ++counters_.foreign;
    else
      ++counters_.malformed;
    return {};
  }
  const auto req = std::get<Request>(r);
  ++counters_.requests;
  const uint8_t b = config_.base_id;
  const auto& cal = config_.calibrations[active_];
  switch (req.op) {
    case Opcode::gauges: {
      bool saturated = false;
      const Gauges g = cal.gauges_for(w, &saturated);
      uint16_t status = config_.status;
      if (saturated) {
        ++counters_.saturated;
        status |= status_bit::kGaugeSaturated;
      }
      if (status) status |= status_bit::kError;
      return {encode(b, GaugesEven{status, {g[0], g[2], g[4]}}),
              encode(b, GaugesOdd{{g[1], g[3], g[5]}})};
    }
    case Opcode::calibration_row: {
      std::vector<can::Frame> out;
      for (uint8_t part = 0; part < 3; ++part)
        out.push_back(encode(
            b, CalibrationPart{part,
                               {static_cast<float>(cal.matrix(req.argument, 2 * part)),
                                static_cast<float>(cal.matrix(req.argument, 2 * part + 1))}}));
      return out;
    }
    case Opcode::serial:
      return {encode(b, Serial{config_.serial})};
    case Opcode::active_calibration:
      // An index the board does not have is refused by acknowledging the one still active.
      if (req.argument < config_.calibrations.size()) active_ = req.argument;
      return {encode(b, ActiveCalibration{active_})};
    case Opcode::counts:
      return {encode(b, Counts{cal.counts_per_force, cal.counts_per_torque})};
    case Opcode::units:
      return {encode(
          b, Units{static_cast<uint8_t>(cal.force_unit), static_cast<uint8_t>(cal.torque_unit)})};
    case Opcode::firmware:
      return {encode(b, config_.firmware)};
    default:
      return {};
  }
}

FaultInjector::FaultInjector(Faults f) : faults_(f) {
  for (double p : {f.drop, f.corrupt, f.delay})
    if (!(p >= 0 && p <= 1)) throw std::invalid_argument("fault probabilities must be in [0, 1]");
}

std::chrono::microseconds FaultInjector::apply(std::vector<can::Frame>& frames) {
  auto rng = SplitMix64::for_item(faults_.seed, n_++);
  std::chrono::microseconds wait{0};
  if (faults_.delay > 0 && rng.uniform() < faults_.delay) {
    wait = faults_.delay_by;
    ++delayed_;
  }
  std::vector<can::Frame> out;
  for (auto f : frames) {
    if (faults_.drop > 0 && rng.uniform() < faults_.drop) {
      ++dropped_;
      continue;
    }
    if (faults_.corrupt > 0 && rng.uniform() < faults_.corrupt) {
      ++corrupted_;
      if (rng.uniform() < 0.5)
        f.dlc = static_cast<uint8_t>((f.dlc + 1 + rng.below(7)) % 9);  // any other length
      else
        f.id = (f.id & ~0xFu) | (0x9u + static_cast<uint32_t>(rng.below(6)));  // 0x9..0xE: unknown
    }
    out.push_back(f);
  }
  frames = std::move(out);
  return wait;
}

WrenchProfile::WrenchProfile(std::vector<Keyframe> keyframes, bool loop)
    : keys_(std::move(keyframes)), loop_(loop) {
  if (keys_.empty()) throw std::invalid_argument("a wrench profile needs a keyframe");
  for (size_t i = 1; i < keys_.size(); ++i)
    if (!(keys_[i].t_s > keys_[i - 1].t_s))
      throw std::invalid_argument("wrench profile keyframe times must increase");
}

WrenchProfile WrenchProfile::load(const std::string& path) {
  const auto root =
      yaml::parse_text<ConfigError>(yaml::read_text<ConfigError>(path, "wrench profile"), path);
  yaml::check_keys<ConfigError>(path, root, {"loop", "keyframes"}, "the wrench profile");
  const bool loop = root["loop"] && root["loop"].as<bool>();
  const auto ks = root["keyframes"];
  if (!ks || !ks.IsSequence() || ks.size() == 0)
    yaml::fail<ConfigError>(path, ks ? ks : root, "keyframes must be a non-empty list");
  std::vector<Keyframe> keys;
  for (const auto& k : ks) {
    yaml::check_keys<ConfigError>(path, k, {"t", "wrench"}, "a keyframe");
    Keyframe kf;
    kf.t_s = yaml::number<ConfigError>(path, k["t"], "t");
    const auto w = k["wrench"];
    if (!w || !w.IsSequence() || w.size() != 6)
      yaml::fail<ConfigError>(path, w ? w : k, "wrench must be [fx, fy, fz, tx, ty, tz] (N, N m)");
    for (int i = 0; i < 6; ++i)
      kf.wrench[i] = yaml::number<ConfigError>(path, w[i], "a wrench value");
    if (!keys.empty() && !(kf.t_s > keys.back().t_s))
      yaml::fail<ConfigError>(path, k["t"], "keyframe times must increase");
    keys.push_back(kf);
  }
  return WrenchProfile(std::move(keys), loop);
}

Vector6 WrenchProfile::at(double t) const {
  if (keys_.size() == 1) return keys_.front().wrench;
  const double t0 = keys_.front().t_s, t1 = keys_.back().t_s;
  if (loop_ && t > t1) t = t0 + std::fmod(t - t0, t1 - t0);
  if (t <= t0) return keys_.front().wrench;
  if (t >= t1) return keys_.back().wrench;
  size_t i = 1;
  while (keys_[i].t_s < t) ++i;
  const auto& a = keys_[i - 1];
  const auto& b = keys_[i];
  const double s = (t - a.t_s) / (b.t_s - a.t_s);
  return a.wrench + s * (b.wrench - a.wrench);
}

}  // namespace afford::hal::ft
