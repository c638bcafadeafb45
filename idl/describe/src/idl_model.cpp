#include "idl_model.hpp"

#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>

namespace orcamesh::idl {
namespace {

struct Token {
  enum Kind { kIdent, kNumber, kString, kPunct, kEnd } kind = kEnd;
  std::string text;
  int line = 0;
};

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Tokens of `text`; #include targets go to `includes`, other preprocessor lines are dropped.
std::vector<Token> tokenize(const std::string& where, const std::string& text, std::vector<std::string>& includes) {
  std::vector<Token> out;
  int line = 1;
  bool line_start = true;
  std::size_t i = 0;
  const auto fail = [&](const std::string& why) { throw std::runtime_error(where + ":" + std::to_string(line) + ": " + why); };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = true;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#' && line_start) {
      const std::size_t end = text.find('\n', i);
      const std::string directive = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (directive.rfind("#include", 0) == 0) {
        const std::size_t open = directive.find_first_of("\"<");
        const std::size_t close = open == std::string::npos ? open : directive.find_first_of("\">", open + 1);
        if (close == std::string::npos) fail("#include without a \"file\"");
        std::string path = directive.substr(open + 1, close - open - 1);
        if (path.size() < 5 || path.compare(path.size() - 4, 4, ".idl") != 0) fail("#include of a file that is not .idl: " + path);
        includes.push_back(path.substr(0, path.size() - 4));
      }
      i = end == std::string::npos ? text.size() : end;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      i = text.find('\n', i);
      if (i == std::string::npos) i = text.size();
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string::npos) fail("unterminated /* comment");
      for (std::size_t k = i; k < end; ++k) line += text[k] == '\n';
      i = end + 2;
      continue;
    }
    Token t;
    t.line = line;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      for (;;) {
        while (j < text.size() && ident_char(text[j])) ++j;
        if (j + 2 < text.size() && text[j] == ':' && text[j + 1] == ':' && ident_char(text[j + 2])) {
          j += 2;
          continue;
        }
        break;
      }
      t.kind = Token::kIdent;
      t.text = text.substr(i, j - i);
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
      t.kind = Token::kNumber;
      t.text = text.substr(i, j - i);
      i = j;
    } else if (c == '"') {
      const std::size_t end = text.find('"', i + 1);
      if (end == std::string::npos) fail("unterminated string");
      t.kind = Token::kString;
      t.text = text.substr(i + 1, end - i - 1);
      i = end + 1;
    } else if (std::string("{}();<>,[]=@-+").find(c) != std::string::npos) {
      t.kind = Token::kPunct;
      t.text = std::string(1, c);
      ++i;
    } else {
      fail(std::string("unexpected character '") + c + "'");
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  out.push_back(end);
  return out;
}

// rosidl's basic type names for IDL's keywords (multi-word ones joined by spaces).
const std::map<std::string, std::string>& basic_types() {
  static const std::map<std::string, std::string> m = {
      {"boolean", "boolean"},       {"octet", "octet"},           {"char", "char"},
      {"wchar", "wchar"},           {"float", "float"},           {"double", "double"},
      {"long double", "long double"}, {"short", "int16"},         {"unsigned short", "uint16"},
      {"long", "int32"},            {"unsigned long", "uint32"},  {"long long", "int64"},
      {"unsigned long long", "uint64"}, {"int8", "int8"},         {"uint8", "uint8"},
      {"int16", "int16"},           {"uint16", "uint16"},         {"int32", "int32"},
      {"uint32", "uint32"},         {"int64", "int64"},           {"uint64", "uint64"}};
  return m;
}

class Parser {
 public:
  Parser(std::string where, std::vector<Token> tokens) : where_(std::move(where)), t_(std::move(tokens)) {}

  std::vector<Struct> run() {
    while (peek().kind != Token::kEnd) definition();
    return std::move(structs_);
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(where_ + ":" + std::to_string(peek().line) + ": " + why +
                             (peek().kind == Token::kEnd ? " (at the end)" : " (at '" + peek().text + "')"));
  }
  const Token& peek(std::size_t ahead = 0) const { return t_[std::min(pos_ + ahead, t_.size() - 1)]; }
  bool at(const std::string& text) const { return peek().kind != Token::kEnd && peek().text == text; }
  Token take() { return t_[pos_ < t_.size() - 1 ? pos_++ : pos_]; }
  void expect(const std::string& text) {
    if (!at(text)) fail("expected '" + text + "'");
    take();
  }
  std::string identifier(const char* what) {
    if (peek().kind != Token::kIdent) fail(std::string("expected ") + what);
    return take().text;
  }

  std::string scope(const std::string& sep) const {
    std::string s;
    for (const std::string& m : modules_) s += m + sep;
    return s;
  }

  void skip_annotations() {
    while (at("@")) {
      take();
      identifier("an annotation name");
      if (at("(")) {
        int depth = 0;
        do {
          if (at("(")) ++depth;
          if (at(")")) --depth;
          if (peek().kind == Token::kEnd) fail("unterminated annotation");
          take();
        } while (depth > 0);
      }
    }
  }

  void definition() {
    skip_annotations();
    if (at("module")) {
      take();
      modules_.push_back(identifier("a module name"));
      expect("{");
      while (!at("}")) {
        if (peek().kind == Token::kEnd) fail("module " + modules_.back() + " is not closed");
        definition();
      }
      take();
      expect(";");
      modules_.pop_back();
    } else if (at("struct")) {
      take();
      Struct s;
      s.type_name = scope("/") + identifier("a struct name");
      expect("{");
      while (!at("}")) s.fields.push_back(member());
      take();
      expect(";");
      if (s.fields.empty()) fail("struct " + s.type_name + " has no member");
      structs_.push_back(std::move(s));
    } else if (at("const")) {
      take();
      type_spec();
      const std::string name = identifier("a constant name");
      expect("=");
      if (at("-") || at("+")) take();
      const Token value = take();
      expect(";");
      if (value.kind == Token::kNumber) {
        try {
          constants_[scope("::") + name] = std::stoull(value.text, nullptr, 0);
        } catch (const std::exception&) {
          // a floating-point constant: never a bound
        }
      }
    } else {
      fail("expected module, struct or const");
    }
  }

  // A bound or size: an integer literal or a constant defined above.
  std::uint64_t positive_integer() {
    const Token t = take();
    if (t.kind == Token::kNumber) {
      try {
        return std::stoull(t.text, nullptr, 0);
      } catch (const std::exception&) {
        fail("'" + t.text + "' is not an integer");
      }
    }
    if (t.kind == Token::kIdent) {
      for (const std::string& name : {t.text, scope("::") + t.text}) {
        const auto it = constants_.find(name);
        if (it != constants_.end()) return it->second;
      }
      fail("constant " + t.text + " is not defined above");
    }
    fail("expected an integer or a constant");
  }

  FieldType type_spec() {
    FieldType f;
    if (at("sequence")) {
      take();
      expect("<");
      const FieldType element = type_spec();
      if (element.container != Container::kNone) fail("a sequence of sequences is outside the subset");
      f = element;
      f.container = Container::kUnboundedSequence;
      if (at(",")) {
        take();
        f.container = Container::kBoundedSequence;
        f.capacity = positive_integer();
      }
      expect(">");
      return f;
    }
    if (at("string") || at("wstring")) {
      f.basic = take().text;
      if (at("<")) {
        take();
        f.string_capacity = positive_integer();
        expect(">");
      }
      return f;
    }
    std::string word = identifier("a type");
    if (word == "unsigned" || word == "long") {
      while (at("long") || at("short") || at("double")) {
        word += ' ';
        word += take().text;
      }
    }
    const auto basic = basic_types().find(word);
    if (basic != basic_types().end()) {
      f.basic = basic->second;
      return f;
    }
    if (word == "unsigned" || word.find(' ') != std::string::npos) fail("unknown type '" + word + "'");
    // A nested type: scoped (pkg::msg::Type) or in the current module.
    const std::string scoped = word.find("::") != std::string::npos ? word : scope("::") + word;
    for (std::size_t i = 0; i < scoped.size(); ++i) {
      const bool sep = scoped.compare(i, 2, "::") == 0;
      f.nested_type += sep ? '/' : scoped[i];
      i += sep ? 1 : 0;
    }
    return f;
  }

  Field member() {
    skip_annotations();
    Field f;
    f.type = type_spec();
    f.name = identifier("a member name");
    if (at("[")) {
      take();
      if (f.type.container != Container::kNone) fail("an array of sequences is outside the subset");
      f.type.container = Container::kArray;
      f.type.capacity = positive_integer();
      expect("]");
      if (at("[")) fail("multi-dimensional arrays are outside the subset");
    }
    expect(";");
    return f;
  }

  std::string where_;
  std::vector<Token> t_;
  std::size_t pos_ = 0;
  std::vector<std::string> modules_;
  std::map<std::string, std::uint64_t> constants_;
  std::vector<Struct> structs_;
};

}  // namespace

IdlFile parse_idl(const std::string& where, const std::string& text) {
  IdlFile file;
  Parser p(where, tokenize(where, text, file.includes));
  file.structs = p.run();
  return file;
}

std::string without_include_guards(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '#' && line.compare(first, 8, "#include") != 0) continue;
    out += line + "\n";
  }
  return out;
}

}  // namespace orcamesh::idl
