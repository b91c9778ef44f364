// Text -> plain data for Acclaim skeletons (ASF) and motions (AMC). No three.js: runs in Node, workers
// and the page alike.
export { parseAsf } from './asf.ts';
export { parseAmc, type AmcOptions } from './amc.ts';
export { ParseError, isParseError, type ParseErrorCode } from './errors.ts';
export type * from './types.ts';
