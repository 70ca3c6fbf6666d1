// roche: tidal failure of irregular rubble-pile satellites.
//   roche <command> [options] <file.prm>
// Exit codes: 0 success, 1 usage error, 2 bad input, 3 failed computation, 4 internal error.
#include "app/command.h"
#include "app/parameter_file.h"
#include "base/errors.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <iostream>
#include <sstream>

namespace {

using roche::app::Command;
using roche::app::command_registry;

constexpr int exit_usage = 1, exit_input = 2, exit_computation = 3, exit_internal = 4;

void print_usage(std::ostream &out) {
  out << "roche " << ROCHE_VERSION
      << " - where and when a tidally loaded rubble-pile satellite fails\n\n"
         "Usage: roche <command> [options] <file.prm>\n"
         "       roche help <command>            what a command does, its options\n"
         "       roche print-parameters <command> every parameter: default, range, unit, doc\n"
         "       roche --version\n\n"
         "Commands:\n";
  for (const auto &[name, factory] : command_registry())
    out << "  " << name << std::string(name.size() < 20 ? 20 - name.size() : 1, ' ')
        << factory()->summary() << "\n";
  out << "\nOptions common to all commands:\n"
         "  --output DIR          output folder (default results/<case name>)\n"
         "  --set \"S/P=value\"     override parameter P of section S (repeatable)\n"
         "\nExit codes: 0 success, 1 usage, 2 bad input, 3 failed computation.\n";
}

std::unique_ptr<Command> find_command(const std::string &name) {
  const auto it = command_registry().find(name);
  if (it == command_registry().end())
    throw std::invalid_argument("unknown command '" + name + "' (see roche --help)");
  return it->second();
}

void print_command_help(const Command &command, std::ostream &out) {
  out << "roche " << command.name() << " [options] <file.prm>\n\n"
      << command.summary() << "\n\n"
      << command.description() << "\n\nOptions:\n"
      << "  --output DIR          output folder (default results/<case name>)\n"
      << "  --set \"S/P=value\"     override a parameter (repeatable)\n";
  for (const auto &option : command.options()) {
    std::string left =
        "--" + option.name + (option.value_name.empty() ? "" : " " + option.value_name);
    out << "  " << left << std::string(left.size() < 22 ? 22 - left.size() : 1, ' ')
        << option.documentation << "\n";
  }
  out << "\nParameters: roche print-parameters " << command.name() << "\n";
}

int print_parameters(const Command &command, const std::string &format) {
  dealii::ParameterHandler prm;
  command.declare_parameters(prm);
  if (format == "prm")
    roche::app::print_parameter_listing(prm, std::cout);
  else if (format == "json")
    prm.print_parameters(std::cout, dealii::ParameterHandler::JSON |
                                        dealii::ParameterHandler::KeepDeclarationOrder);
  else if (format == "short")
    prm.print_parameters(std::cout, dealii::ParameterHandler::ShortPRM |
                                        dealii::ParameterHandler::KeepDeclarationOrder);
  else
    throw std::invalid_argument("unknown --format '" + format + "' (prm, short or json)");
  return 0;
}

int run_command(const Command &command, const std::vector<std::string> &args) {
  roche::app::CommandContext context;
  std::string output;
  std::vector<std::string> positional;
  const auto specs = command.options();
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    std::string inline_value;
    bool has_inline = false;
    if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos &&
        arg.rfind("--set", 0) != 0) {
      inline_value = arg.substr(arg.find('=') + 1);
      arg = arg.substr(0, arg.find('='));
      has_inline = true;
    }
    auto value = [&](const std::string &name) {
      if (has_inline)
        return inline_value;
      if (i + 1 >= args.size())
        throw std::invalid_argument("option --" + name + " needs a value");
      return args[++i];
    };
    if (arg == "--output" || arg == "-o") {
      output = value("output");
    } else if (arg == "--set") {
      context.overrides.push_back(value("set"));
    } else if (arg.rfind("--set=", 0) == 0) {
      context.overrides.push_back(arg.substr(6));
    } else if (arg.rfind("-", 0) == 0 && arg.size() > 1) {
      const std::string name = arg.substr(arg.find_first_not_of('-'));
      bool known = false;
      for (const auto &spec : specs)
        if (spec.name == name) {
          context.options[name] = spec.value_name.empty() ? "" : value(name);
          known = true;
        }
      if (!known)
        throw std::invalid_argument("unknown option " + arg + " for roche " + command.name() +
                                    " (see roche help " + command.name() + ")");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 1)
    throw std::invalid_argument("roche " + command.name() + " needs exactly one parameter file " +
                                "(see roche help " + command.name() + ")");

  dealii::ParameterHandler prm;
  command.declare_parameters(prm);
  context.parameter_file = positional.front();
  roche::app::read_parameter_file(prm, context.parameter_file, context.overrides);
  context.parameters = &prm;
  context.case_directory = std::filesystem::absolute(context.parameter_file).parent_path();
  context.case_name = context.parameter_file.stem().string();
  if (prm.subsection_path_exists({"Output"})) {
    prm.enter_subsection("Output");
    if (const std::string name = prm.get("Case name"); !name.empty())
      context.case_name = name;
    prm.leave_subsection();
  }
  context.output_directory = output.empty() ? std::filesystem::path("results") / context.case_name
                                            : std::filesystem::path(output);
  std::filesystem::create_directories(context.output_directory);
  try {
    return command.run(context);
  } catch (const roche::InputError &error) {
    // A value the patterns accepted but the command rejects ("Body/Density (kg m-3) must be
    // > 0"): say where it came from, the file and line or the --set.
    throw roche::InputError(roche::app::locate_parameter_error(prm, context.parameter_file,
                                                               context.overrides, error.what()));
  }
}

} // namespace

int main(int argc, char **argv) {
  // MPI is initialised for every command (the solver needs it); single-threaded deal.II tasks.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      print_usage(std::cout);
      return args.empty() ? exit_usage : 0;
    }
    if (args[0] == "--version") {
      std::cout << "roche " << ROCHE_VERSION << "\n";
      return 0;
    }
    if (args[0] == "help") {
      if (args.size() < 2) {
        print_usage(std::cout);
        return 0;
      }
      print_command_help(*find_command(args[1]), std::cout);
      return 0;
    }
    if (args[0] == "print-parameters") {
      if (args.size() < 2)
        throw std::invalid_argument(
            "usage: roche print-parameters <command> [--format prm|short|json]");
      std::string format = "prm";
      if (args.size() >= 4 && args[2] == "--format")
        format = args[3];
      return print_parameters(*find_command(args[1]), format);
    }
    const auto command = find_command(args[0]);
    return run_command(*command, {args.begin() + 1, args.end()});
  } catch (const std::invalid_argument &error) {
    if (root)
      std::cerr << "roche: error: " << error.what() << "\n";
    return exit_usage;
  } catch (const roche::InputError &error) {
    if (root)
      std::cerr << "roche: error: " << error.what() << "\n";
    return exit_input;
  } catch (const roche::ComputationError &error) {
    if (root)
      std::cerr << "roche: computation failed: " << error.what() << "\n";
    return exit_computation;
  } catch (const std::exception &error) {
    if (root)
      std::cerr << "roche: internal error: " << roche::app::one_line_message(error) << "\n";
    return exit_internal;
  }
}
