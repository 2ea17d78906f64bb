#include "fmu_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <set>

#include "../capi/stepping.hpp"
#include "cli_common.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/core/version.hpp"

namespace fs = std::filesystem;

namespace trackdyn::cli {

namespace {
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

// FNV-1a, 64 bit.
std::uint64_t fnv1a(const std::string& s, std::uint64_t h) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// A GUID from the scenario as packaged and the model identifier: the same FMU content, the same GUID.
std::string guid_of(const analysis::PreparedScenario& prep, const std::string& id) {
  std::string all = id + '\n' + std::string(trackdyn::version()) + '\n';
  for (const auto& f : prep.echo) all += f.name + '\n' + f.text + '\n';
  const std::uint64_t a = fnv1a(all, 14695981039346656037ull), b = fnv1a(all, 1099511628211ull * 31u);
  return fmt::format("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48,
                     b & 0xffffffffffffull);
}

// The shortest text that reads back as exactly `v`.
std::string real_text(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "0"; }

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw ConfigError(path.string(), "", "cannot write this file");
}

std::string model_description(const analysis::PreparedScenario& prep, const std::string& id, const std::string& guid,
                              int version) {
  const bool v3 = version == 3;
  const sim::Model& m = *prep.model;
  const auto& in = m.input_variables();
  const auto& out = m.output_variables();
  // Start values: an input's is its schedule's value at t = 0 (what acts until the importer sets it).
  std::vector<double> u0(in.size());
  m.scheduled_inputs(0.0, u0);
  const auto params = capi::fmu_parameters(prep);
  std::set<std::string> units;
  for (const auto& v : in) units.insert(v.unit);
  for (const auto& v : out) units.insert(v.unit);
  for (const auto& p : params) units.insert(p.unit);
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format(
      "<fmiModelDescription fmiVersion=\"{}\" modelName=\"{}\" {}=\"{}\" description=\"{}\" generationTool=\"trackdyn "
      "{}\" variableNamingConvention=\"structured\"{}>\n",
      v3 ? "3.0" : "2.0", xml_escape(prep.setup.name.empty() ? id : prep.setup.name), v3 ? "instantiationToken" : "guid",
      guid, xml_escape(prep.setup.description), trackdyn::version(), v3 ? "" : " numberOfEventIndicators=\"0\"");
  if (v3)
    x += fmt::format(
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" "
        "canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"false\" "
        "providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" hasEventMode=\"false\" "
        "mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" "
        "providesIntermediateUpdate=\"false\"/>\n",
        id);
  else
    x += fmt::format(
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" "
        "canInterpolateInputs=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" "
        "canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"false\" "
        "providesDirectionalDerivative=\"false\"/>\n",
        id);
  x += "  <UnitDefinitions>\n";
  for (const auto& u : units) x += fmt::format("    <Unit name=\"{}\"/>\n", xml_escape(u));
  x += "  </UnitDefinitions>\n";
  x += "  <LogCategories>\n    <Category name=\"logError\"/>\n    <Category name=\"logStatusDiscard\"/>\n"
       "    <Category name=\"logAll\"/>\n  </LogCategories>\n";
  x += fmt::format("  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>\n",
                   prep.setup.duration_s, prep.setup.integrator.relative_tolerance,
                   prep.setup.output_interval_s > 0 ? prep.setup.output_interval_s : 0.01);
  x += "  <ModelVariables>\n";
  // One real variable: FMI 2.0's ScalarVariable with a Real element, FMI 3.0's Float64 element. `attributes`
  // are those of the variable (causality ...), `value` those of its type (unit, start, min, max).
  auto variable = [&](const std::string& name, unsigned vr, const std::string& attributes, const std::string& doc,
                      const std::string& value) {
    if (v3)
      return fmt::format("    <Float64 name=\"{}\" valueReference=\"{}\" {} description=\"{}\" {}/>\n", xml_escape(name),
                         vr, attributes, xml_escape(doc), value);
    return fmt::format("    <ScalarVariable name=\"{}\" valueReference=\"{}\" {} description=\"{}\">\n      <Real {}/>\n"
                       "    </ScalarVariable>\n",
                       xml_escape(name), vr, attributes, xml_escape(doc), value);
  };
  unsigned vr = 0;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const auto& v = in[k];
    x += variable(capi::fmu_variable_name(true, v), vr++, "causality=\"input\" variability=\"continuous\"", v.doc,
                  fmt::format("unit=\"{}\" start=\"{}\"{}{}", xml_escape(v.unit), real_text(u0[k]),
                              std::isfinite(v.min) ? fmt::format(" min=\"{}\"", v.min) : "",
                              std::isfinite(v.max) ? fmt::format(" max=\"{}\"", v.max) : ""));
  }
  for (const auto& v : out) {
    const bool discrete = v.unit == "mode" || v.unit == "-";
    x += variable(capi::fmu_variable_name(false, v), vr++,
                  fmt::format("causality=\"output\" variability=\"{}\" initial=\"calculated\"",
                              discrete ? "discrete" : "continuous"),
                  v.doc, fmt::format("unit=\"{}\"", xml_escape(v.unit)));
  }
  // Parameters: set before ExitInitializationMode (applied as --set overrides, checked as they are).
  for (const auto& p : params)
    x += variable(capi::fmu_parameter_name(p), vr++, "causality=\"parameter\" variability=\"fixed\" initial=\"exact\"",
                  p.doc, fmt::format("unit=\"{}\" start=\"{}\"", xml_escape(p.unit), real_text(p.start)));
  x += "  </ModelVariables>\n  <ModelStructure>\n";
  // The outputs and the initial unknowns: FMI 2.0 names them by index (from 1), FMI 3.0 by value reference.
  for (const char* kind : {"Outputs", "InitialUnknowns"}) {
    if (!v3) x += fmt::format("    <{}>\n", kind);
    for (std::size_t k = 0; k < out.size(); ++k)
      x += v3 ? fmt::format("    <{} valueReference=\"{}\"/>\n", kind == std::string("Outputs") ? "Output" : "InitialUnknown",
                            in.size() + k)
              : fmt::format("      <Unknown index=\"{}\"/>\n", in.size() + k + 1);
    if (!v3) x += fmt::format("    </{}>\n", kind);
  }
  x += "  </ModelStructure>\n</fmiModelDescription>\n";
  return x;
}
}  // namespace

const char* fmu_platform_folder(int fmi_version) { return fmi_version == 3 ? "x86_64-linux" : "linux64"; }

std::string stage_fmu(const analysis::PreparedScenario& prep, const std::string& id, const fs::path& binary,
                      const fs::path& dir, int fmi_version) {
  if (fmi_version != 2 && fmi_version != 3)
    throw ConfigError({}, "--fmi-version", fmt::format("expected 2 or 3, got {}", fmi_version));
  bool ok = !id.empty() && !(id[0] >= '0' && id[0] <= '9');
  for (char c : id) ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
  if (!ok)
    throw ConfigError({}, "--out", fmt::format("the FMU's name '{}' must be a C identifier (letters, digits, _)", id));
  if (!fs::is_regular_file(binary))
    throw ConfigError({}, "fmu", fmt::format("the FMU binary '{}' is missing (build the trackdyn_fmu target)", binary.string()));
  const std::string guid = guid_of(prep, id);
  const fs::path binaries = dir / "binaries" / fmu_platform_folder(fmi_version);
  fs::create_directories(binaries);
  fs::create_directories(dir / "resources");
  write_file(dir / "modelDescription.xml", model_description(prep, id, guid, fmi_version));
  fs::copy_file(binary, binaries / (id + ".so"), fs::copy_options::overwrite_existing);
  for (const auto& f : prep.echo) write_file(dir / "resources" / f.name, f.text);
  write_file(dir / "resources" / capi::kFmuGuidFile, guid + "\n");
  return guid;
}

fs::path fmu_binary() {
  if (const char* env = std::getenv("TRACKDYN_FMU_BINARY"); env && *env) return env;
  if (fs::is_regular_file(TRACKDYN_FMU_BUILD_BINARY)) return TRACKDYN_FMU_BUILD_BINARY;
  return TRACKDYN_FMU_INSTALLED_BINARY;
}

void add_fmu_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string scenario, out;
    std::vector<std::string> sets;
    bool quiet = false;
    int fmi_version = 2;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("fmu", "package a scenario as an FMI 2.0 or 3.0 co-simulation FMU (docs/cosimulation.md)");
  cmd->add_option("scenario", o->scenario, "scenario YAML file")->required();
  cmd->add_option("--out", o->out, "the FMU file to write, NAME.fmu (NAME is its model identifier)")->required();
  cmd->add_option("--set", o->sets, "override a scenario parameter, e.g. drive.cletrac.brake_factor=1.4");
  cmd->add_option("--fmi-version", o->fmi_version, "the FMI version of the FMU: 2 (FMI 2.0, the default) or 3 (FMI 3.0)")
      ->check(CLI::IsMember({2, 3}));
  cmd->add_flag("--quiet,-q", o->quiet, "no report on stdout");
  cmd->callback([o, &exit_code] {
    const fs::path out(o->out);
    if (out.extension() != ".fmu") throw UsageError(fmt::format("--out: expected a file NAME.fmu, got '{}'", o->out));
    const auto prep = analysis::prepare_scenario(o->scenario, o->sets);
    if (!prep.impossible.empty()) {
      fmt::print(stderr, "trackdyn: {}: cannot be run: {}\n", o->scenario, prep.impossible);
      exit_code = kImpossible;
      return;
    }
    const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    if (!fs::is_directory(parent))
      throw UsageError(fmt::format("--out: the folder '{}' does not exist", parent.string()));
    const fs::path staging = parent / (out.filename().string() + ".tmpdir");
    const fs::path tmp = fs::absolute(parent / (out.filename().string() + ".tmp"));
    register_temp_file(tmp);
    fs::remove_all(staging);
    fs::remove(tmp);
    std::string guid;
    int rc = 0;
    try {
      guid = stage_fmu(prep, out.stem().string(), fmu_binary(), staging, o->fmi_version);
      rc = run_program({TRACKDYN_ZIP, "-q", "-r", "-X", tmp.string(), "modelDescription.xml", "binaries", "resources"},
                       {}, staging.string());
    } catch (...) {
      fs::remove_all(staging);
      throw;
    }
    fs::remove_all(staging);
    if (rc != 0) {
      fs::remove(tmp);
      unregister_temp_file(tmp);
      fmt::print(stderr, "trackdyn: internal error: zip ({}) failed with status {}\n", TRACKDYN_ZIP, rc);
      exit_code = kInternal;
      return;
    }
    fs::rename(tmp, out);
    unregister_temp_file(tmp);
    if (!o->quiet)
      fmt::print("{}: FMI {}.0, {} inputs, {} outputs, {} parameters, {} {}\n", o->out, o->fmi_version,
                 prep.model->input_variables().size(), prep.model->output_variables().size(),
                 capi::fmu_parameters(prep).size(), o->fmi_version == 3 ? "instantiation token" : "GUID", guid);
    exit_code = kOk;
  });
}

}  // namespace trackdyn::cli
