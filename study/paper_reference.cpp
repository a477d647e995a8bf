#include "study/paper_reference.hpp"

#include <stdexcept>

namespace gmaponet::study {

extern const char* const kPaperReferenceJson;

namespace {

Metric metricFrom(const std::string& name) {
  for (Metric m : {Metric::Nce, Metric::Ar, Metric::Pptc, Metric::Frv, Metric::Oasr, Metric::Success, Metric::Spl}) {
    if (toString(m) == name) return m;
  }
  throw std::invalid_argument("unknown metric '" + name + "'");
}

template <typename T>
std::optional<T> optionalField(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  return j.at(key).get<T>();
}

}  // namespace

std::optional<double> PaperReference::value(const std::string& table, const std::string& algorithm, int ne,
                                            Metric m) const {
  for (const PaperRow& r : rows) {
    if (r.table != table || r.algorithm != algorithm || r.ne != ne) continue;
    switch (m) {
      case Metric::Nce:
        return r.nce;
      case Metric::Ar:
        return r.ar;
      case Metric::Frv:
        return r.frv;
      case Metric::Oasr:
        return r.oasr;
      case Metric::Pptc:
        if (r.pptc) return *r.pptc ? 1.0 : 0.0;
        return std::nullopt;
      case Metric::Success:
      case Metric::Spl:
        return std::nullopt;
    }
  }
  return std::nullopt;
}

PaperReference parsePaperReference(const nlohmann::json& j) {
  PaperReference p;
  std::string where = "source";
  try {
    p.citation = j.at("source").at("citation").get<std::string>();
    p.doi = j.at("source").at("doi").get<std::string>();
    p.transcription = j.at("source").at("transcription").get<std::string>();
    where = "notes";
    for (const auto& n : j.at("notes")) p.notes.push_back(n.get<std::string>());
    for (const auto& [table, t] : j.at("tables").items()) {
      where = "tables." + table;
      for (const auto& r : t.at("rows")) {
        PaperRow row;
        row.table = table;
        row.algorithm = r.at("algorithm").get<std::string>();
        row.ne = r.at("ne").get<int>();
        row.nce = optionalField<double>(r, "nce");
        row.ar = optionalField<double>(r, "ar");
        row.frv = optionalField<double>(r, "frv");
        row.oasr = optionalField<double>(r, "oasr");
        row.pptc = optionalField<bool>(r, "pptc");
        p.rows.push_back(row);
      }
    }
    for (const auto& c : j.at("claims")) {
      Claim claim;
      claim.id = c.at("id").get<std::string>();
      where = "claims." + claim.id;
      claim.table = c.at("table").get<std::string>();
      (void)parsePreset(claim.table);
      claim.where = c.at("where").get<std::string>();
      claim.text = c.at("text").get<std::string>();
      claim.metric = metricFrom(c.at("metric").get<std::string>());
      if (c.contains("better")) {
        const std::string better = c.at("better").get<std::string>();
        if (better != "lower" && better != "higher") throw std::invalid_argument("better must be lower or higher");
        claim.lower_is_better = better == "lower";
      }
      claim.paper_relative = optionalField<double>(c, "paper_relative");
      if (c.contains("comparisons")) {
        for (const auto& k : c.at("comparisons")) {
          claim.comparisons.push_back({k.at("subject").get<std::string>(), k.at("baseline").get<std::string>(),
                                       k.at("ne").get<std::vector<int>>()});
        }
      }
      if (c.contains("completion")) {
        for (const auto& k : c.at("completion")) {
          claim.completion.push_back(
              {k.at("algorithm").get<std::string>(), k.at("ne").get<int>(), k.at("completes").get<bool>()});
        }
      }
      if (claim.comparisons.empty() == claim.completion.empty())
        throw std::invalid_argument("a claim has comparisons or completion statements");
      p.claims.push_back(claim);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("paper reference: " + where + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("paper reference: " + where + ": " + e.what());
  }
  return p;
}

const PaperReference& paperReference() {
  static const PaperReference reference = parsePaperReference(nlohmann::json::parse(kPaperReferenceJson));
  return reference;
}

}  // namespace gmaponet::study
