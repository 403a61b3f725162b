// dca completion bash and dca man: the bash completion script and the man
// page, both written from the CLI11 tree main.cpp builds, so that a verb or a
// flag registered there shows up in both, with no second list to keep in step.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/verbs.hpp"
#include "core/physics_version.hpp"
#include "core/version.hpp"

namespace dca::cli {

std::string version_line() {
  return std::string("dca ") + core::version() + " (physics version " +
         std::to_string(core::kPhysicsVersion) + ", git " + core::git_hash() + ", " +
         core::build_type() + ")";
}

namespace {

// One command of the tree: dca, dca run, dca calibrate surface-tension.
struct Command {
  std::string path;
  const CLI::App* app;
  std::vector<const CLI::Option*> options, positionals;
  std::vector<const CLI::App*> subcommands;
};

// CLI11 hides what has an empty group; an option group is a nameless App
// whose options belong to its parent.
void collect_options(const CLI::App* app, Command& c) {
  for (const CLI::Option* o : app->get_options()) {
    if (o->get_group().empty()) continue;
    (o->nonpositional() ? c.options : c.positionals).push_back(o);
  }
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name().empty()) collect_options(sub, c);
}

void walk(const CLI::App* app, const std::string& path, std::vector<Command>& out) {
  Command c{path, app, {}, {}, {}};
  collect_options(app, c);
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; }))
    if (!sub->get_name().empty() && !sub->get_group().empty()) c.subcommands.push_back(sub);
  out.push_back(c);
  for (const CLI::App* sub : c.subcommands) walk(sub, path + " " + sub->get_name(), out);
}

std::vector<Command> commands(const CLI::App& root) {
  std::vector<Command> out;
  walk(&root, "dca", out);
  return out;
}

bool is_flag(const CLI::Option* o) {
  return o->get_items_expected_max() == 0;
}

std::vector<std::string> names(const CLI::Option* o) {
  std::vector<std::string> n;
  for (const auto& s : o->get_snames()) n.push_back("-" + s);
  for (const auto& l : o->get_lnames()) n.push_back("--" + l);
  return n;
}

// An option's type name is its type and then each validator's description,
// joined by ':' ("INT:INT in [0 - 256]", "TEXT:FILE", "TEXT:{sessile,tube}").
std::vector<std::string> type_parts(const CLI::Option* o) {
  std::vector<std::string> parts;
  std::stringstream ss(o->get_type_name());
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.empty()) parts.push_back("TEXT");
  return parts;
}

bool is_set(const std::string& part) {
  return part.size() > 2 && part.front() == '{' && part.back() == '}';
}

// The values an IsMember check allows ("{sessile,tube}"), or none.
std::vector<std::string> choices(const CLI::Option* o) {
  std::vector<std::string> words;
  for (const auto& p : type_parts(o)) {
    if (!is_set(p)) continue;
    std::stringstream ss(p.substr(1, p.size() - 2));
    for (std::string w; std::getline(ss, w, ',');) words.push_back(w);
  }
  return words;
}

// What a value may be, as the completion offers it: "file", "dir", "none" (a
// number: nothing to offer) or "words a b c" (an IsMember set).
std::string value_kind(const CLI::Option* o) {
  if (const auto words = choices(o); !words.empty()) {
    std::string kind = "words";
    for (const auto& w : words) kind += " " + w;
    return kind;
  }
  const auto parts = type_parts(o);
  for (std::size_t k = 1; k < parts.size(); ++k) {
    if (parts[k] == "DIR") return "dir";
    if (parts[k] == "FILE" || parts[k].rfind("PATH", 0) == 0) return "file";
  }
  // Untyped text here is a path more often than not (--db, --out, --samples).
  return parts[0] == "TEXT" ? "file" : "none";
}

// The placeholder for an option's value: its choices (sessile|tube), what a
// validator says it is (FILE, DIR), or else its type (TEXT, INT, FLOAT).
std::string metavar(const CLI::Option* o) {
  std::string set;
  for (const auto& w : choices(o)) set += (set.empty() ? "" : "|") + w;
  if (!set.empty()) return set;
  const auto parts = type_parts(o);
  for (std::size_t k = 1; k < parts.size(); ++k)
    if (parts[k] == "FILE" || parts[k] == "DIR") return parts[k];
  return parts[0];
}

// A word for a shell script between single quotes.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string join(const std::vector<std::string>& v, const std::string& sep = " ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// The tables are shell case statements over the command path; the driver
// below walks the words typed so far to find the command and whether the word
// under the cursor is an option's value.
constexpr const char* kBashDriver = R"(
_dca() {
  local cur=${COMP_WORDS[COMP_CWORD]} cmd=dca word opt= i skip=0 npos=0 REPLY
  for ((i = 1; i < COMP_CWORD; i++)); do
    word=${COMP_WORDS[i]}
    if ((skip)); then
      # --opt=value arrives as three words when '=' breaks words.
      [[ $word == = ]] || skip=0
      continue
    fi
    if [[ $word == -?* ]]; then
      opt=${word%%=*}
      _dca_value "$cmd" "$opt"
      [[ $REPLY == flag || $word == *=* ]] || skip=1
      continue
    fi
    _dca_subcommands "$cmd"
    if ((npos == 0)) && [[ " $REPLY " == *" $word "* ]]; then
      cmd="$cmd $word"
    else
      npos=$((npos + 1))
    fi
  done
  [[ $cur == = ]] && cur=
  if ((skip)); then
    _dca_value "$cmd" "$opt"
  elif [[ $cur == -* ]]; then
    _dca_options "$cmd"
    mapfile -t COMPREPLY < <(compgen -W "$REPLY" -- "$cur")
    return 0
  else
    _dca_subcommands "$cmd"
    if [[ -n $REPLY ]]; then
      mapfile -t COMPREPLY < <(compgen -W "$REPLY" -- "$cur")
      return 0
    fi
    _dca_positional "$cmd" "$npos"
  fi
  case $REPLY in
    file)
      compopt -o filenames 2> /dev/null
      mapfile -t COMPREPLY < <(compgen -f -- "$cur") ;;
    dir)
      compopt -o filenames 2> /dev/null
      mapfile -t COMPREPLY < <(compgen -d -- "$cur") ;;
    words\ *) mapfile -t COMPREPLY < <(compgen -W "${REPLY#words }" -- "$cur") ;;
    *) COMPREPLY=() ;;
  esac
  return 0
}
complete -F _dca dca
)";

void print_bash(const CLI::App& root) {
  const auto cmds = commands(root);
  std::cout << "# bash completion for dca, written by 'dca completion bash' from the command\n"
               "# table of "
            << version_line()
            << ".\n# Source it, or install it as share/bash-completion/completions/dca.\n\n";
  std::cout << "_dca_subcommands() {\n  case $1 in\n";
  for (const auto& c : cmds) {
    std::vector<std::string> subs;
    for (const auto* s : c.subcommands) subs.push_back(s->get_name());
    if (!subs.empty())
      std::cout << "    " << sh_quote(c.path) << ") REPLY=" << sh_quote(join(subs)) << " ;;\n";
  }
  std::cout << "    *) REPLY= ;;\n  esac\n}\n\n_dca_options() {\n  case $1 in\n";
  for (const auto& c : cmds) {
    std::vector<std::string> opts;
    for (const auto* o : c.options)
      for (const auto& n : names(o)) opts.push_back(n);
    std::cout << "    " << sh_quote(c.path) << ") REPLY=" << sh_quote(join(opts)) << " ;;\n";
  }
  std::cout << "    *) REPLY= ;;\n  esac\n}\n\n"
               "# What follows option $2 of command $1: file, dir, none (nothing to offer),\n"
               "# words W..., or flag: no value.\n"
               "_dca_value() {\n  case $1/$2 in\n";
  for (const auto& c : cmds)
    for (const auto* o : c.options) {
      if (is_flag(o)) continue;
      std::vector<std::string> patterns;
      for (const auto& n : names(o)) patterns.push_back(sh_quote(c.path + "/" + n));
      std::cout << "    " << join(patterns, "|") << ") REPLY=" << sh_quote(value_kind(o))
                << " ;;\n";
    }
  std::cout << "    *) REPLY=flag ;;\n  esac\n}\n\n"
               "# What the positional argument number $2 (from 0) of command $1 may be.\n"
               "_dca_positional() {\n  case $1/$2 in\n";
  for (const auto& c : cmds) {
    int index = 0;
    for (const auto* p : c.positionals) {
      // One that takes several values takes the rest: '*' after the exact
      // indices of those before it.
      const bool rest = p->get_items_expected_max() > 1;
      std::cout << "    "
                << (rest ? sh_quote(c.path + "/") + "*"
                         : sh_quote(c.path + "/" + std::to_string(index)))
                << ") REPLY=" << sh_quote(value_kind(p)) << " ;;\n";
      if (rest) break;
      ++index;
    }
  }
  std::cout << "    *) REPLY=file ;;\n  esac\n}\n" << kBashDriver;
}

// Text for a roff text line: a backslash printed as one, a hyphen that starts
// a word (an option, a minus) as \- so that it stays an ASCII '-' when pasted,
// and a line that would start with '.' or '\'' (a request) guarded with \&.
std::string roff(const std::string& s, bool all_hyphens = false) {
  std::string out;
  bool line_start = true;
  char prev = ' ';
  for (char ch : s) {
    if (line_start && (ch == '.' || ch == '\'')) out += "\\&";
    if (ch == '\\')
      out += "\\e";
    else if (ch == '-' && (all_hyphens || prev == ' ' || prev == '-' || prev == '(' ||
                           prev == '[' || prev == '\n'))
      out += "\\-";
    else
      out += ch;
    line_start = ch == '\n';
    prev = ch;
  }
  return out;
}

std::string bold(const std::string& s) {
  return "\\fB" + roff(s, true) + "\\fR";
}
std::string italic(const std::string& s) {
  return "\\fI" + roff(s, true) + "\\fR";
}

// Each option as a tagged paragraph: its names and value, then what it does,
// its range or choices, its default.
void print_option_list(const Command& c) {
  for (const auto* p : c.positionals)
    std::cout << ".TP\n" << italic(p->get_name(true)) << "\n" << roff(p->get_description()) << "\n";
  for (const auto* o : c.options) {
    std::vector<std::string> tag;
    for (const auto& n : names(o)) tag.push_back(bold(n));
    std::cout << ".TP\n" << join(tag, ", ");
    if (!is_flag(o)) std::cout << " " << italic(metavar(o));
    std::cout << "\n" << roff(o->get_description()) << "\n";
    // The checks the metavar does not already show (ranges), as --help does.
    std::vector<std::string> notes;
    const auto parts = type_parts(o);
    for (std::size_t k = 1; k < parts.size(); ++k)
      if (parts[k] != "FILE" && parts[k] != "DIR" && !is_set(parts[k]))
        notes.push_back("Allowed: " + parts[k] + ".");
    if (o->get_required()) notes.push_back("Required.");
    if (!o->get_default_str().empty()) notes.push_back("Default: " + o->get_default_str() + ".");
    if (!notes.empty()) std::cout << ".br\n" << roff(join(notes)) << "\n";
  }
}

// The usage line of a command: its path, [options], its subcommand or its
// positionals (optional ones in brackets).
std::string synopsis(const Command& c) {
  std::string s = bold(c.path) + " [" + italic("options") + "]";
  if (!c.subcommands.empty()) s += " " + italic("verb");
  for (const auto* p : c.positionals) {
    std::string arg = italic(p->get_name(true));
    if (p->get_items_expected_max() > 1) arg += "\\ .\\|.\\|.";
    s += " " + (p->get_required() ? arg : "[" + arg + "]");
  }
  return s;
}

// The app's description without its "dca: " prefix, for NAME.
std::string summary(const CLI::App& root) {
  const std::string& d = root.get_description();
  return d.rfind("dca: ", 0) == 0 ? d.substr(5) : d;
}

void print_man(const CLI::App& root) {
  const auto cmds = commands(root);
  const Command& top = cmds.front();
  // No date: the page is generated at build time and should not change
  // between two builds of one commit.
  std::cout << ".TH DCA 1 \"\" \"dca " << core::version() << "\" \"User Commands\"\n"
            << ".\\\" Written by 'dca man' from the command table of " << version_line() << ".\n"
            << ".SH NAME\ndca \\- " << roff(summary(root)) << "\n.SH SYNOPSIS\n"
            << synopsis(top) << "\n.br\n"
            << bold("dca --version") << "\n.br\n"
            << bold("dca") << " " << italic("verb") << " " << bold("--help") << "\n";
  std::cout << ".SH DESCRIPTION\n"
            << bold("dca") << " runs, stores and analyses " << roff(summary(root))
            << ". The first argument names a verb: what to do.\n.PP\n"
            << "Each verb parses its options, runs, and prints a short table, or with "
            << bold("--json") << " one JSON object on standard output; progress goes to "
            << "standard error (" << bold("--quiet") << " silences it).\n"
            << ".SH OPTIONS\n";
  print_option_list(top);
  std::cout << ".SH VERBS\n";
  for (std::size_t k = 1; k < cmds.size(); ++k) {
    const Command& c = cmds[k];
    std::cout << ".SS " << roff(c.path.substr(4), true) << "\n"
              << synopsis(c) << "\n.PP\n"
              << roff(c.app->get_description()) << "\n";
    if (!c.subcommands.empty()) {
      std::vector<std::string> subs;
      for (const auto* s : c.subcommands) subs.push_back(bold(c.path + " " + s->get_name()));
      std::cout << ".PP\nOne of: " << join(subs, ", ") << ".\n";
    }
    print_option_list(c);
  }
  std::cout
      << ".SH EXIT STATUS\n"
      << ".TP\n0\nSuccess.\n"
      << ".TP\n1\nAn error: bad input, a scene error, a calibration that could not be fitted.\n"
      << ".TP\n2\nThe runs completed but some failed or were unstable (" << bold("dca run") << ", "
      << bold("dca study") << ", " << bold("dca selftest") << ").\n"
      << ".TP\n3\nUnder " << bold("mpirun") << ", " << bold("dca study")
      << " lost a worker rank; every run is stored.\n"
      << ".TP\n100 and above\nThe command line could not be parsed (CLI11's codes).\n"
      << ".SH SEE ALSO\n"
      << bold("mpirun") << "(1), " << bold("sqlite3") << "(1)\n.PP\n"
      << "The source's README.md, docs/usage.md, docs/design.md and docs/model.md.\n";
}

}  // namespace

Verb add_completion(CLI::App& app) {
  auto shell = std::make_shared<std::string>();
  auto* comp = app.add_subcommand(
      "completion", "print a shell completion script, generated from this binary's verbs");
  comp->add_option("shell", *shell, "the shell (only bash for now)")
      ->required()
      ->check(CLI::IsMember({"bash"}));
  return {comp, [&app, shell] {
            print_bash(app);  // *shell is bash: the only choice
            return 0;
          }};
}

Verb add_man(CLI::App& app) {
  auto* man = app.add_subcommand(
      "man", "print the man page (roff), generated from this binary's verbs; view with man -l -");
  return {man, [&app] {
            print_man(app);
            return 0;
          }};
}

}  // namespace dca::cli
