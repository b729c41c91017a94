// Validates Kubernetes manifests against the Kubernetes API schemas, with the
// validators of the npm package kubernetes-models (the OpenAPI schemas of the
// Kubernetes release it names, compiled with ajv): each document of each
// YAML file is built as its kind's model and validated: types, required
// fields, enums and formats. Fields the schema does not know are not
// rejected (the Kubernetes schemas allow them, and so does the API server
// unless it validates strictly), so a misspelt optional field passes.
//
//   node validate_manifests.mjs deploy/k8s/*.yaml
import { readFileSync } from "node:fs";
import { parseAllDocuments } from "yaml";

const groups = { v1: "v1", "apps/v1": "apps/v1", "autoscaling/v2": "autoscaling/v2", "policy/v1": "policy/v1" };

async function modelOf(document) {
  const path = groups[document.apiVersion];
  if (!path) throw new Error(`apiVersion ${document.apiVersion} is not one this project uses`);
  const module = await import(`kubernetes-models/${path}/${document.kind}`);
  return new module[document.kind](document);
}

let failures = 0;
let documents = 0;
for (const file of process.argv.slice(2)) {
  for (const parsed of parseAllDocuments(readFileSync(file, "utf8"))) {
    if (parsed.errors.length) {
      console.error(`${file}: YAML: ${parsed.errors[0].message}`);
      failures++;
      continue;
    }
    const document = parsed.toJS();
    if (document === null) continue;
    documents++;
    try {
      (await modelOf(document)).validate();
      console.log(`ok   ${file}: ${document.kind} ${document.metadata?.name}`);
    } catch (error) {
      console.error(`FAIL ${file}: ${document.kind} ${document.metadata?.name}: ${error.message}`);
      failures++;
    }
  }
}
console.log(`${documents} documents, ${failures} failures`);
process.exit(failures === 0 && documents > 0 ? 0 : 1);
