#include "llm_backends/reference/lexicon.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <deque>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include <stdio_ext.h>
#include <sys/stat.h>
#include <unistd.h>

extern "C" {
#include <wn.h>
}

namespace lipbench::llm::reference {

namespace {

const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};

/// The WordNet C library keeps global state (open files, static buffers) and is not reentrant:
/// every call into it holds this lock. It guards the library only; our data lives in Lexicon.
std::mutex& wordnet_lock() {
  static std::mutex lock;
  return lock;
}

/// A synset: its part of speech and byte offset in the data file.
struct SynsetId {
  int pos = NOUN;
  long offset = 0;
  bool operator<(const SynsetId& o) const {
    return std::tie(pos, offset) < std::tie(o.pos, o.offset);
  }
  bool operator==(const SynsetId& o) const = default;
};

/// What the lexicon needs of one synset: its words (syntactic markers removed), its gloss and
/// its hypernyms and "similar to" links.
struct SynsetData {
  std::vector<std::string> words;
  std::string gloss;
  std::vector<SynsetId> hypernyms;
  std::vector<SynsetId> hyponyms;
  std::vector<SynsetId> similar;
};

/// Direct access to the database; every member must be called with wordnet_lock() held.
class WordNet {
 public:
  WordNet() {
    static bool opened = false;  // guarded by wordnet_lock(), like the library it describes
    if (!opened) {
      if (wninit() != 0) {
        throw std::runtime_error(
            "reference model: cannot open the WordNet database (install wordnet-base; WNHOME or "
            "WNSEARCHDIR may name its directory)");
      }
      read_without_seeks();
      load_exception_words();
      opened = true;
    }
  }

  /// The synsets of a word (spaces as underscores) in sense order; the base form is tried
  /// when the word itself is not an entry (piled -> pile, cubes -> cube).
  std::vector<SynsetId> senses(std::string word, int pos) {
    std::replace(word.begin(), word.end(), ' ', '_');
    std::vector<SynsetId> out = lookup(word, pos);
    if (!out.empty()) return out;
    if (!may_have_base_form(word, pos)) return out;
    std::vector<char> buffer(word.begin(), word.end());
    buffer.push_back('\0');
    for (char* base = morphstr(buffer.data(), pos); base; base = morphstr(nullptr, pos)) {
      out = lookup(base, pos);
      if (!out.empty()) {
        // morphstr keeps state between calls: finish its sequence before returning.
        while (morphstr(nullptr, pos)) {
        }
        return out;
      }
    }
    return out;
  }

  SynsetData synset(SynsetId id) {
    SynsetData data;
    std::vector<char> empty{'\0'};
    SynsetPtr s = read_synset(id.pos, id.offset, empty.data());
    if (!s) return data;
    for (int i = 0; i < s->wcount; ++i) {
      std::string w = s->words[i];
      if (auto paren = w.find('('); paren != std::string::npos) w.resize(paren);
      std::transform(w.begin(), w.end(), w.begin(),
                     [](unsigned char c) { return c == '_' ? ' ' : std::tolower(c); });
      data.words.push_back(w);
    }
    if (s->defn) data.gloss = s->defn;
    // The database writes glosses in parentheses: "(the colour of ...)".
    if (data.gloss.size() >= 2 && data.gloss.front() == '(' && data.gloss.back() == ')')
      data.gloss = data.gloss.substr(1, data.gloss.size() - 2);
    for (int i = 0; i < s->ptrcount; ++i) {
      SynsetId target{s->ppos[i], s->ptroff[i]};
      if (s->ptrtyp[i] == HYPERPTR || s->ptrtyp[i] == INSTANCE) data.hypernyms.push_back(target);
      if (s->ptrtyp[i] == HYPOPTR) data.hyponyms.push_back(target);
      if (s->ptrtyp[i] == SIMPTR) data.similar.push_back(target);
    }
    free_synset(s);
    return data;
  }

 private:
  /// Replaces the library's index and data streams by ones that seek without a system call.
  static void read_without_seeks();

  /// The words of the exception lists (noun.exc, ...; irregular forms: mice, went), per part of
  /// speech, read once at open; nullopt for a list that could not be read.
  static std::array<std::optional<std::unordered_set<std::string>>, NUMPARTS + 1>&
  exception_words() {
    static std::array<std::optional<std::unordered_set<std::string>>, NUMPARTS + 1> words;
    return words;
  }

  static void load_exception_words() {
    const char* directory = SetSearchdir();  // the library's own buffer
    if (!directory) return;
    const std::string dir = directory;
    for (int pos = 1; pos <= NUMPARTS; ++pos) {
      std::ifstream in(dir + "/" + partnames[pos] + ".exc");
      if (!in) continue;
      std::unordered_set<std::string> words;
      std::string line;
      while (std::getline(in, line)) words.insert(line.substr(0, line.find(' ')));
      exception_words()[pos] = std::move(words);
    }
  }

  /// False when the library's morphstr can give no base form of `word`: a single lower-case
  /// word that is on no exception list of `pos` and ends in none of the suffixes of its
  /// detachment rules (nouns -s, -men, -ful; verbs -s, -ed, -ing; adjectives -er, -est;
  /// adverbs none). Spares the library's binary search of the exception file, which it reads
  /// with system calls; everything else goes to morphstr as before.
  static bool may_have_base_form(const std::string& word, int pos) {
    if (pos < 1 || pos > NUMPARTS || !exception_words()[pos]) return true;
    if (!std::all_of(word.begin(), word.end(), [](unsigned char c) { return std::islower(c); }))
      return true;
    if (exception_words()[pos]->count(word)) return true;
    auto ends = [&](std::string_view suffix) {
      return word.size() > suffix.size() &&
             word.compare(word.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    switch (pos) {
      case NOUN:
        return ends("s") || ends("men") || ends("ful");
      case VERB:
        return ends("s") || ends("ed") || ends("ing");
      case ADJ:
        return ends("er") || ends("est");
      default:
        return false;
    }
  }

  std::vector<SynsetId> lookup(const std::string& word, int pos) {
    std::vector<char> buffer(word.begin(), word.end());
    buffer.push_back('\0');
    std::vector<SynsetId> out;
    IndexPtr index = index_lookup(buffer.data(), pos);
    if (!index) return out;
    for (int i = 0; i < index->off_cnt; ++i)
      out.push_back({pos, static_cast<long>(index->offset[i])});
    free_index(index);
    return out;
  }
};

/// A stream over a file read with pread(2) in blocks of kBlockBytes, the blocks kept in memory
/// while the process's budget of kept blocks lasts (kBlocksKept, shared by all the files): the
/// position is kept here, so a seek is no system call, and a read from a kept block none. The
/// top of a binary search of an index (the lines every search probes first) is read once per
/// process; the rest costs one pread each.
struct BlockFile {
  static constexpr std::size_t kBlockBytes = 1024;
  static constexpr std::size_t kBlocksKept = 2048;  // 2 MiB in all

  int descriptor = -1;
  off_t position = 0;
  off_t size = 0;
  std::size_t* blocks_kept = nullptr;  // the budget shared by the files, guarded by wordnet_lock()
  std::unordered_map<off_t, std::string> blocks;

  static ssize_t read(void* cookie, char* buffer, std::size_t length) {
    auto& f = *static_cast<BlockFile*>(cookie);
    if (f.position >= f.size || length == 0) return 0;
    const off_t block = f.position / static_cast<off_t>(kBlockBytes);
    auto it = f.blocks.find(block);
    if (it == f.blocks.end()) {
      std::string bytes(kBlockBytes, '\0');
      const ssize_t got =
          pread(f.descriptor, bytes.data(), kBlockBytes, block * static_cast<off_t>(kBlockBytes));
      if (got < 0) return -1;
      bytes.resize(static_cast<std::size_t>(got));
      if (*f.blocks_kept >= kBlocksKept) return f.copy(bytes, buffer, length);
      ++*f.blocks_kept;
      it = f.blocks.emplace(block, std::move(bytes)).first;
    }
    return f.copy(it->second, buffer, length);
  }

  /// Copies from `bytes` (the block holding the position) to the end of the block at most.
  ssize_t copy(const std::string& bytes, char* buffer, std::size_t length) {
    const auto from = static_cast<std::size_t>(position % static_cast<off_t>(kBlockBytes));
    if (from >= bytes.size()) return 0;
    const std::size_t n = std::min(length, bytes.size() - from);
    std::memcpy(buffer, bytes.data() + from, n);
    position += static_cast<off_t>(n);
    return static_cast<ssize_t>(n);
  }

  static int seek(void* cookie, off64_t* offset, int whence) {
    auto& f = *static_cast<BlockFile*>(cookie);
    const off64_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? f.position : f.size;
    if (base + *offset < 0) return -1;
    f.position = static_cast<off_t>(base + *offset);
    *offset = f.position;
    return 0;
  }

  static int close(void* cookie) {
    auto* f = static_cast<BlockFile*>(cookie);
    const int result = ::close(f->descriptor);
    delete f;
    return result;
  }
};

/// Replaces the library's streams of the index and data files, once per process, by BlockFile
/// streams: the library's binary search of an index seeks about seventeen times a word and
/// reads a synset after a seek, and a stdio stream makes an lseek(2) and a read(2) call for each;
/// these make a pread(2) for a block not kept and nothing for a kept one. At most 3 MiB are kept.
/// A file whose stream cannot be replaced keeps its own.
void WordNet::read_without_seeks() {
  static std::size_t blocks_kept = 0;  // guarded by wordnet_lock()
  // Synsets are read at random places, and Lexicon keeps what it needs of them: only the
  // index files keep their blocks.
  static std::size_t no_budget = BlockFile::kBlocksKept;
  // The replaced streams stay open to the end of the process, as the library's own do; the
  // list keeps their BlockFiles reachable, so that a leak checker does not count them as lost.
  static auto* const open_files = new std::vector<BlockFile*>();
  for (FILE** files : {indexfps, datafps}) {
    for (int pos = 1; pos <= NUMPARTS; ++pos) {
      FILE*& file = files[pos];
      if (!file) continue;
      struct stat info {};
      if (fstat(fileno(file), &info) != 0) continue;
      const int descriptor = dup(fileno(file));
      if (descriptor < 0) continue;
      auto* blocked = new BlockFile{
          descriptor, 0, info.st_size, files == indexfps ? &blocks_kept : &no_budget, {}};
      FILE* replacement =
          fopencookie(blocked, "r", {BlockFile::read, nullptr, BlockFile::seek, BlockFile::close});
      if (!replacement) {
        BlockFile::close(blocked);
        continue;
      }
      open_files->push_back(blocked);
      // A small buffer: every search seeks, and each seek discards what the buffer holds.
      setvbuf(replacement, nullptr, _IOFBF, 512);
      // The library reads a character at a time; wordnet_lock() already serialises every call.
      __fsetlocking(replacement, FSETLOCKING_BYCALLER);
      std::fclose(file);
      file = replacement;
    }
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// True when `word` starts at `at` in `text` as a whole word, also as a plural (-s, -es).
bool word_at(const std::string& text, std::size_t at, const std::string& word) {
  if (text.compare(at, word.size(), word) != 0) return false;
  if (at > 0 && std::isalpha(static_cast<unsigned char>(text[at - 1]))) return false;
  std::size_t end = at + word.size();
  if (text.compare(end, 2, "es") == 0 &&
      !(end + 2 < text.size() && std::isalpha(static_cast<unsigned char>(text[end + 2]))))
    end += 2;
  else if (text.compare(end, 1, "s") == 0)
    end += 1;
  return end >= text.size() || !std::isalpha(static_cast<unsigned char>(text[end]));
}

/// The position of the first whole-word occurrence of `word` in `text` (npos when none).
std::size_t find_word(const std::string& text, const std::string& word) {
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    if (word_at(text, at, word)) return at;
  }
  return std::string::npos;
}

/// The words of a text (letters and inner hyphens), lower case.
std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (char raw : text + ' ') {
    const auto c = static_cast<unsigned char>(raw);
    if (std::isalpha(c) || (c == '-' && !word.empty())) {
      word += static_cast<char>(std::tolower(c));
    } else if (!word.empty()) {
      while (!word.empty() && word.back() == '-') word.pop_back();
      words.push_back(word);
      word.clear();
    }
  }
  return words;
}

/// The basic colour a word of a gloss names: one of the eleven basic colour terms (the four and
/// purple, violet, orange, brown, pink, white, black, grey), also as the head of a compound
/// ("yellow-green" -> green) or with -ish ("reddish" -> red, marked as a modifier); empty when the
/// word names none.
std::string basic_colour(const std::string& word, bool& modifier) {
  static const std::set<std::string> basic{"red",    "blue",   "yellow", "green", "purple",
                                           "violet", "orange", "brown",  "pink",  "white",
                                           "black",  "grey",   "gray"};
  modifier = false;
  std::string head = word.substr(word.rfind('-') == std::string::npos ? 0 : word.rfind('-') + 1);
  if (basic.count(head)) return head;
  for (const char* suffix : {"ish", "dish"}) {
    if (head.ends_with(suffix) && basic.count(head.substr(0, head.size() - std::strlen(suffix)))) {
      modifier = true;
      return head.substr(0, head.size() - std::strlen(suffix));
    }
  }
  if (head == "bluish" || head == "blueish") {
    modifier = true;
    return "blue";
  }
  return "";
}

/// The colour a gloss of a colour sense describes: the head of its first colour phrase, when it
/// is one of the four ("a yellow-green color" -> green; "of a yellowish brown color" -> brown,
/// none). A colour "between" two others is none of them.
std::string gloss_colour(const std::string& gloss) {
  const std::string definition = gloss.substr(0, gloss.find(';'));
  if (find_word(definition, "between") != std::string::npos) return "";
  std::string head;
  bool in_phrase = false;
  for (const auto& w : words_of(definition)) {
    bool modifier = false;
    const std::string colour = basic_colour(w, modifier);
    if (colour.empty()) {
      if (in_phrase) break;
      continue;
    }
    in_phrase = true;
    head = colour;
    if (!modifier) break;  // the head of the phrase: "yellowish brown" ends at brown
  }
  return std::find(kColours.begin(), kColours.end(), head) != kColours.end() ? head : "";
}

/// The length of the common prefix of two words.
std::size_t common_prefix(const std::string& a, const std::string& b) {
  std::size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  return n;
}

}  // namespace

struct Lexicon::Caches {
  mutable std::mutex mutex;  // guards the maps below
  std::map<SynsetId, SynsetData> synsets;
  std::map<std::string, std::string> colour, thing_colour, modifier_colour, kind;
  std::map<std::string, std::vector<std::string>> colour_class;
  std::map<std::string, Action> action;
  std::map<std::string, bool> known, colour_term;
  std::map<std::string, std::string> relation;
  std::map<std::string, bool> kind_below;  // "noun|ancestor" -> is_kind_of
  /// Every single word of a synset below one of the four colours (hyponym closure), with its
  /// colour: the stems that colour words WordNet lacks are matched against (built on first use).
  std::optional<std::vector<std::pair<std::string, std::string>>> colour_words;
  SynsetId colour_root;  ///< color#n1, the visual property
  SynsetId chromatic;    ///< chromatic#a3, "having hue": the head of the adjectives of colour
  /// The noun synsets of the four colours (red#n1, ...), and their glosses.
  std::vector<std::pair<std::string, SynsetId>> colour_synsets;
  std::set<SynsetId> bowl_roots, block_roots;
  std::vector<std::pair<Action, std::set<SynsetId>>> action_roots;

  /// Synset data, read once (call with wordnet_lock() held).
  const SynsetData& data(WordNet& wn, SynsetId id) {
    auto it = synsets.find(id);
    if (it == synsets.end()) it = synsets.emplace(id, wn.synset(id)).first;
    return it->second;
  }

  /// The synset and its hypernyms up the chain (call with wordnet_lock() held).
  std::set<SynsetId> closure(WordNet& wn, SynsetId start) {
    std::set<SynsetId> seen{start};
    std::deque<SynsetId> todo{start};
    while (!todo.empty()) {
      SynsetId id = todo.front();
      todo.pop_front();
      for (const auto& h : data(wn, id).hypernyms) {
        if (seen.insert(h).second) todo.push_back(h);
      }
    }
    return seen;
  }

  static bool meets(const std::set<SynsetId>& a, const std::set<SynsetId>& b) {
    return std::any_of(a.begin(), a.end(), [&](const SynsetId& id) { return b.count(id) > 0; });
  }

  /// The colour a colour sense's gloss describes, for the earliest noun sense below color#n1 or
  /// adjective sense of colour (a satellite of chromatic#a3): olive "a yellow-green color" ->
  /// green (call with wordnet_lock() held).
  std::string described_colour(WordNet& wn, const std::string& word) {
    for (const auto& sense : wn.senses(word, NOUN)) {
      if (closure(wn, sense).count(colour_root)) return gloss_colour(lower(data(wn, sense).gloss));
    }
    for (const auto& sense : wn.senses(word, ADJ)) {
      const auto& similar = data(wn, sense).similar;
      if (std::find(similar.begin(), similar.end(), chromatic) != similar.end())
        return gloss_colour(lower(data(wn, sense).gloss));
    }
    return "";
  }

  /// The words below the four colours (call with wordnet_lock() held).
  const std::vector<std::pair<std::string, std::string>>& colour_word_list(WordNet& wn) {
    if (colour_words) return *colour_words;
    colour_words.emplace();
    for (const auto& [colour, root] : colour_synsets) {
      std::set<SynsetId> seen{root};
      std::deque<SynsetId> todo{root};
      while (!todo.empty()) {
        const SynsetData& d = data(wn, todo.front());
        todo.pop_front();
        for (const auto& w : d.words) {
          if (w.find(' ') == std::string::npos) colour_words->emplace_back(w, colour);
        }
        for (const auto& h : d.hyponyms) {
          if (seen.insert(h).second) todo.push_back(h);
        }
      }
    }
    return *colour_words;
  }

  /// The colour whose synset a noun sense reaches (call with wordnet_lock() held).
  std::string noun_colour(WordNet& wn, const std::string& word) {
    for (const auto& sense : wn.senses(word, NOUN)) {
      auto chain = closure(wn, sense);
      for (const auto& [colour, id] : colour_synsets) {
        if (chain.count(id)) return colour;
      }
    }
    return "";
  }
};

Lexicon::Lexicon() : caches_(std::make_unique<Caches>()) {
  std::lock_guard lock(wordnet_lock());
  WordNet wn;
  auto sense = [&](const std::string& word, int pos, std::size_t number) -> SynsetId {
    auto all = wn.senses(word, pos);
    if (all.size() < number) {
      throw std::runtime_error("reference model: WordNet lacks sense " + std::to_string(number) +
                               " of '" + word + "' (WordNet 3.0 expected)");
    }
    return all[number - 1];
  };
  // The colour senses of the four colour nouns (WordNet 3.0 numbering).
  for (const auto& c : kColours) caches_->colour_synsets.emplace_back(c, sense(c, NOUN, 1));
  caches_->colour_root = sense("color", NOUN, 1);
  caches_->chromatic = sense("chromatic", ADJ, 3);
  // Bowls: vessels (bowl, basin, pot, jar) and dishes (dish, cup).
  caches_->bowl_roots = {sense("vessel", NOUN, 3), sense("dish", NOUN, 1),
                         sense("crockery", NOUN, 1)};
  // Blocks: solid shapes (cube, cuboid, prism), blocks, building materials (brick).
  caches_->block_roots = {sense("solid", NOUN, 3), sense("block", NOUN, 1),
                          sense("building material", NOUN, 1)};
  // Actions, in the order they are tried: the most specific first, "place" last.
  caches_->action_roots = {
      {Action::stack, {sense("pile", VERB, 1)}},
      {Action::swap, {sense("exchange", VERB, 1), sense("swap", VERB, 1)}},
      {Action::fill, {sense("fill", VERB, 1)}},
      {Action::empty, {sense("empty", VERB, 1)}},
      {Action::gather, {sense("gather", VERB, 1), sense("collect", VERB, 1)}},
      {Action::arrange, {sense("arrange", VERB, 1)}},
      {Action::place, {sense("put", VERB, 1), sense("move", VERB, 2)}},
  };
}

Lexicon::~Lexicon() = default;

std::string Lexicon::colour_of(const std::string& raw) const {
  const std::string word = lower(raw);
  if (std::find(kColours.begin(), kColours.end(), word) != kColours.end()) return word;
  if (word.size() < 3) return "";
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->colour.find(word); it != caches_->colour.end()) return it->second;
  }
  std::string colour;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    Caches& c = *caches_;
    colour = c.noun_colour(wn, word);
    if (colour.empty()) {
      // An adjective of colour (a satellite of "chromatic") whose synset holds a colour noun:
      // golden {gold, gilt, ...} -> gold -> yellow. Other senses do not count ("low" shares a
      // synset with "blue" in the sense "depressed").
      for (const auto& sense : wn.senses(word, ADJ)) {
        const auto& similar = c.data(wn, sense).similar;
        if (std::none_of(similar.begin(), similar.end(),
                         [&](const SynsetId& id) { return id == c.chromatic; }))
          continue;
        for (const auto& w : c.data(wn, sense).words) {
          if (std::find(kColours.begin(), kColours.end(), w) != kColours.end())
            colour = w;
          else if (w != word)
            colour = c.noun_colour(wn, w);
          if (!colour.empty()) break;
        }
        if (!colour.empty()) break;
      }
    }
  }
  if (colour.empty()) {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    colour = caches_->described_colour(wn, word);
  }
  if (colour.empty()) {
    // Compounds: the head (last part) decides (sky-blue, blood-red, lime-green); "X-coloured"
    // and "X-like" (a block that resembles X: only its colour can) take the colour of X.
    auto dash = word.rfind('-');
    if (dash != std::string::npos && dash + 1 < word.size()) {
      const std::string head = word.substr(dash + 1), modifier = word.substr(0, dash);
      if (head == "coloured" || head == "colored" || head == "like")
        colour = colour_of_thing(modifier);
      else
        colour = colour_of(head);
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->colour[word] = colour;
  return colour;
}

std::string Lexicon::colour_of_thing(const std::string& raw) const {
  return thing_colour(raw, false);
}

std::string Lexicon::colour_of_modifier(const std::string& raw) const {
  return thing_colour(raw, true);
}

std::string Lexicon::thing_colour(const std::string& raw, bool earliest_sense) const {
  const std::string noun = lower(raw);
  if (std::string own = colour_of(noun); !own.empty()) return own;
  auto& cache = earliest_sense ? caches_->modifier_colour : caches_->thing_colour;
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = cache.find(noun); it != cache.end()) return it->second;
  }
  std::string colour;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    Caches& c = *caches_;
    // A modifier counts only as a noun WordNet knows (not "the", whose word is in every gloss).
    const auto senses = wn.senses(noun, NOUN);
    // The colour defined by the thing: blue is "the color of the clear sky".
    for (const auto& [name, id] : c.colour_synsets) {
      if (earliest_sense && senses.empty()) break;
      if (colour.empty() && find_word(lower(c.data(wn, id).gloss), noun) != std::string::npos)
        colour = name;
    }
    // The thing described by its colour: a lemon is a "yellow oval fruit".
    for (const auto& sense : senses) {
      if (!colour.empty()) break;
      std::string gloss = lower(c.data(wn, sense).gloss);
      gloss = gloss.substr(0, gloss.find(';'));  // the definition, not the examples
      // A modifier: only a definition that describes the thing by its colour at once ("the green
      // acidic fruit", "elongated crescent-shaped yellow fruit"), in its first five words.
      if (earliest_sense) {
        std::size_t words = 0, at = 0;
        for (; at < gloss.size() && words < 5; ++at) words += gloss[at] == ' ';
        gloss = gloss.substr(0, at);
      }
      std::size_t first = std::string::npos;
      for (const auto& name : kColours) {
        if (auto at = find_word(gloss, name); at < first) {
          first = at;
          colour = name;
        }
      }
    }
  }
  if (colour.empty()) {
    // Hand additions: things whose colour the shipped suites name but WordNet's glosses do not.
    static const std::map<std::string, std::string> hand{
        {"sea", "blue"},    // "the colour of the sea" (G3); WordNet: "a division of an ocean"
        {"ocean", "blue"},  // the same as the sea
        {"fire", "red"},    // "the colour of fire" (G3); WordNet: "the event of something burning"
        {"leaf", "green"},  // "the colour of leaves"; WordNet: "the main organ of photosynthesis"
        {"leaves", "green"},  // the plural, as written (the lookup keys the word as said)
    };
    if (auto it = hand.find(noun); it != hand.end()) colour = it->second;
  }
  std::lock_guard lock(caches_->mutex);
  cache[noun] = colour;
  return colour;
}

std::vector<std::string> Lexicon::colour_class(const std::string& raw) const {
  const std::string adjective = lower(raw);
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->colour_class.find(adjective); it != caches_->colour_class.end())
      return it->second;
  }
  std::vector<std::string> colours;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    for (const auto& sense : wn.senses(adjective, ADJ)) {
      const std::string gloss = lower(caches_->data(wn, sense).gloss);
      // Only senses about colour: WordNet marks them "(color)" or "(of color)".
      if (gloss.rfind("(color)", 0) != 0 && gloss.rfind("(of color)", 0) != 0) continue;
      for (const auto& c : kColours) {
        if (find_word(gloss, c) != std::string::npos) colours.push_back(c);
      }
      if (!colours.empty()) break;
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->colour_class[adjective] = colours;
  return colours;
}

std::string Lexicon::kind_of(const std::string& raw) const {
  const std::string noun = lower(raw);
  // Words of the domain's places and arrangements: never objects, whatever WordNet says.
  static const std::set<std::string> places{
      "corner", "corners", "side",    "sides",    "edge",      "edges", "middle",  "centre",
      "center", "table",   "counter", "top",      "bottom",    "left",  "right",   "spot",
      "spots",  "place",   "places",  "position", "positions", "tower", "towers",  "stack",
      "stacks", "pile",    "piles",   "heap",     "order",     "room",  "kitchen", "base",
      "one",    "ones",    "colour",  "color",    "end",       "row",   "line",    "front",
      "back",   "shelf",   "area",    "surface",  "way",       "rest",  "other",   "others"};
  if (places.count(noun) || noun.size() < 3) return "";
  // Hand additions: nouns the shipped suites use for the objects whose most frequent WordNet
  // sense is something else.
  static const std::map<std::string, std::string> hand{
      {"box", "block"},  // G2 "the yellow box" is a block; WordNet's box is a container
      {"boxes", "block"},
      {"piece", "block"},  // "the red piece"; WordNet: "a separate part of a whole"
      {"pieces", "block"},
      {"container", "bowl"},  // what holds blocks; WordNet's container is also a box's hypernym
      {"containers", "bowl"},
  };
  if (auto it = hand.find(noun); it != hand.end()) return it->second;
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->kind.find(noun); it != caches_->kind.end()) return it->second;
  }
  std::string kind;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    Caches& c = *caches_;
    auto senses = wn.senses(noun, NOUN);
    if (!senses.empty()) {
      auto chain = c.closure(wn, senses.front());
      if (Caches::meets(chain, c.bowl_roots))
        kind = "bowl";
      else if (Caches::meets(chain, c.block_roots))
        kind = "block";
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->kind[noun] = kind;
  return kind;
}

Action Lexicon::action_of(const std::string& raw) const {
  const std::string verb = lower(raw);
  // Hand additions: verbs of the domain whose WordNet senses do not lead to its actions.
  static const std::map<std::string, Action> hand{
      {"stack", Action::stack},    // WordNet's first sense is "load or cover with stacks" (fill)
      {"stacked", Action::stack},  // the same, inflected
      {"stacking", Action::stack}, {"stacks", Action::stack},
      {"take", Action::place},    // "take X to Y"; WordNet's frequent senses are "get hold of"
      {"return", Action::place},  // "return X to Y"; WordNet: "go back", "give back"
      {"build", Action::stack},   // "build a tower"; WordNet: "make by combining materials"
      {"make", Action::stack},    // "make a tower/pile"
      {"line", Action::arrange},  // "line up"; WordNet's line is "cover the interior"
      {"keep", Action::place},    // "keep X in the living room"
      {"leave", Action::place},   // "leave X on Y"
  };
  if (auto it = hand.find(verb); it != hand.end()) return it->second;
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->action.find(verb); it != caches_->action.end()) return it->second;
  }
  Action action = Action::none;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    Caches& c = *caches_;
    // The earliest sense that leads to an action decides; within it the most specific action.
    for (const auto& sense : wn.senses(verb, VERB)) {
      auto chain = c.closure(wn, sense);
      for (const auto& [candidate, roots] : c.action_roots) {
        if (Caches::meets(chain, roots)) {
          action = candidate;
          break;
        }
      }
      if (action != Action::none) break;
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->action[verb] = action;
  return action;
}

std::string Lexicon::colour_by_stem(const std::string& raw) const {
  const std::string word = lower(raw);
  if (word.size() < 5 || known(word)) return "";
  std::lock_guard lock(wordnet_lock());
  WordNet wn;
  std::lock_guard caches_lock(caches_->mutex);
  std::size_t best = 0;
  std::set<std::string> colours;
  for (const auto& [w, colour] : caches_->colour_word_list(wn)) {
    const std::size_t n = common_prefix(word, w);
    if (n < 5 || 2 * n < word.size() || n < best) continue;
    if (n > best) colours.clear();
    best = n;
    colours.insert(colour);
  }
  return colours.size() == 1 ? *colours.begin() : "";
}

bool Lexicon::is_kind_of(const std::string& raw, const std::string& ancestor) const {
  const std::string noun = lower(raw);
  const std::string key = noun + "|" + lower(ancestor);
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->kind_below.find(key); it != caches_->kind_below.end())
      return it->second;
  }
  bool below = false;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    const auto senses = wn.senses(noun, NOUN);
    const auto roots = wn.senses(lower(ancestor), NOUN);
    below = !senses.empty() && !roots.empty() &&
            caches_->closure(wn, senses.front()).count(roots.front()) > 0;
  }
  std::lock_guard lock(caches_->mutex);
  caches_->kind_below[key] = below;
  return below;
}

std::string Lexicon::relation_of(const std::string& raw) const {
  const std::string word = lower(raw);
  // The relation words the semantic layer reads, with the relation each names.
  static const std::vector<std::pair<std::string, std::string>> seeds{
      {"opposite", "opposite"}, {"diagonal", "opposite"}, {"diagonally", "opposite"},
      {"below", "below"},       {"under", "below"},       {"beneath", "below"},
      {"above", "above"},       {"over", "above"},        {"left", "left"},
      {"right", "right"},       {"adjacent", "adjacent"}, {"beside", "adjacent"}};
  for (const auto& [seed, relation] : seeds) {
    if (word == seed) return relation;
  }
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->relation.find(word); it != caches_->relation.end()) return it->second;
  }
  std::string found;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    for (int pos : {ADJ, ADV}) {
      for (const auto& sense : wn.senses(word, pos)) {
        const SynsetData& d = caches_->data(wn, sense);
        for (const auto& [seed, relation] : seeds) {
          if (found.empty() && std::find(d.words.begin(), d.words.end(), seed) != d.words.end())
            found = relation;
        }
        // The first relation word of the definition.
        const std::string gloss = lower(d.gloss).substr(0, lower(d.gloss).find(';'));
        std::size_t first = std::string::npos;
        std::string named;
        for (const auto& [seed, relation] : seeds) {
          if (seed == "left" || seed == "right" || seed == "over") continue;  // too many senses
          if (auto at = find_word(gloss, seed); at < first) {
            first = at;
            named = relation;
          }
        }
        if (found.empty()) found = named;
        if (!found.empty()) break;
      }
      if (!found.empty()) break;
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->relation[word] = found;
  return found;
}

bool Lexicon::is_colour_term(const std::string& raw) const {
  const std::string word = lower(raw);
  if (!colour_of(word).empty()) return true;
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->colour_term.find(word); it != caches_->colour_term.end())
      return it->second;
  }
  bool found = false;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    std::lock_guard caches_lock(caches_->mutex);
    Caches& c = *caches_;
    auto is_colour_noun = [&](const std::string& w) {
      for (const auto& sense : wn.senses(w, NOUN)) {
        if (c.closure(wn, sense).count(c.colour_root)) return true;
      }
      return false;
    };
    found = is_colour_noun(word);
    for (const auto& sense : wn.senses(word, ADJ)) {
      const auto& similar = c.data(wn, sense).similar;
      if (std::none_of(similar.begin(), similar.end(),
                       [&](const SynsetId& id) { return id == c.chromatic; }))
        continue;
      for (const auto& w : c.data(wn, sense).words)
        found = found || (w != word && is_colour_noun(w));
    }
  }
  std::lock_guard lock(caches_->mutex);
  caches_->colour_term[word] = found;
  return found;
}

bool Lexicon::known(const std::string& raw) const {
  const std::string word = lower(raw);
  {
    std::lock_guard lock(caches_->mutex);
    if (auto it = caches_->known.find(word); it != caches_->known.end()) return it->second;
  }
  bool found = false;
  {
    std::lock_guard lock(wordnet_lock());
    WordNet wn;
    for (int pos : {NOUN, VERB, ADJ, ADV}) found = found || !wn.senses(word, pos).empty();
  }
  std::lock_guard lock(caches_->mutex);
  caches_->known[word] = found;
  return found;
}

}  // namespace lipbench::llm::reference
