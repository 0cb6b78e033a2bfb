// ESLint (flat config) for the dashboard's JavaScript; deploy/check-js.sh runs it.
// server/ui/*.js: ES modules the browser loads as they are (no bundler).
// tests/dashboard/*.mjs: node scripts; their page.evaluate() callbacks run in the page.
import js from "@eslint/js";
import globals from "globals";

export default [
  js.configs.recommended,
  {
    files: ["server/ui/*.js"],
    languageOptions: { ecmaVersion: 2022, sourceType: "module", globals: globals.browser },
  },
  {
    files: ["tests/dashboard/*.mjs"],
    languageOptions: {
      ecmaVersion: 2022,
      sourceType: "module",
      // The page's globals that the page.evaluate() callbacks use, and no others.
      globals: { ...globals.node, document: "readonly", location: "readonly", window: "readonly" },
    },
  },
  {
    rules: {
      eqeqeq: "error",
      "no-nested-ternary": "error",
      "no-unused-vars": ["error", { argsIgnorePattern: "^_" }],
      "no-var": "error",
      "prefer-const": "error",
    },
  },
];
