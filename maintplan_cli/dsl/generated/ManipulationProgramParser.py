# Generated from ManipulationProgram.g4 by ANTLR 4.13.2
# encoding: utf-8
from antlr4 import *
from io import StringIO
import sys
if sys.version_info[1] > 5:
	from typing import TextIO
else:
	from typing.io import TextIO

def serializedATN():
    return [
        4,1,55,222,2,0,7,0,2,1,7,1,2,2,7,2,2,3,7,3,2,4,7,4,2,5,7,5,2,6,7,
        6,2,7,7,7,2,8,7,8,2,9,7,9,2,10,7,10,2,11,7,11,2,12,7,12,2,13,7,13,
        2,14,7,14,2,15,7,15,2,16,7,16,1,0,1,0,5,0,37,8,0,10,0,12,0,40,9,
        0,1,0,5,0,43,8,0,10,0,12,0,46,9,0,1,0,1,0,1,1,1,1,1,1,1,1,5,1,54,
        8,1,10,1,12,1,57,9,1,1,2,1,2,1,2,1,2,1,2,1,2,1,2,1,2,1,2,1,2,1,2,
        1,2,1,2,1,2,5,2,73,8,2,10,2,12,2,76,9,2,1,2,1,2,3,2,80,8,2,1,3,1,
        3,1,3,3,3,85,8,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,3,3,95,8,3,1,3,
        1,3,3,3,99,8,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,3,3,109,8,3,1,4,1,
        4,1,4,1,4,3,4,115,8,4,1,5,1,5,3,5,119,8,5,1,5,3,5,122,8,5,1,5,1,
        5,3,5,126,8,5,1,5,1,5,5,5,130,8,5,10,5,12,5,133,9,5,1,5,3,5,136,
        8,5,1,5,1,5,1,6,1,6,1,6,1,6,5,6,144,8,6,10,6,12,6,147,9,6,1,7,1,
        7,3,7,151,8,7,1,7,1,7,3,7,155,8,7,1,7,1,7,3,7,159,8,7,1,8,1,8,1,
        8,1,8,3,8,165,8,8,1,9,1,9,1,9,1,9,1,9,1,10,1,10,1,10,1,10,1,10,1,
        11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,3,11,188,8,
        11,3,11,190,8,11,1,12,1,12,1,12,1,12,1,13,1,13,1,13,1,13,1,14,1,
        14,5,14,202,8,14,10,14,12,14,205,9,14,1,14,1,14,1,15,1,15,1,15,1,
        15,5,15,213,8,15,10,15,12,15,216,9,15,1,15,1,15,1,16,1,16,1,16,0,
        0,17,0,2,4,6,8,10,12,14,16,18,20,22,24,26,28,30,32,0,5,1,0,2,7,1,
        0,16,19,1,0,26,28,1,0,35,38,1,0,50,51,233,0,34,1,0,0,0,2,49,1,0,
        0,0,4,79,1,0,0,0,6,108,1,0,0,0,8,114,1,0,0,0,10,116,1,0,0,0,12,139,
        1,0,0,0,14,150,1,0,0,0,16,164,1,0,0,0,18,166,1,0,0,0,20,171,1,0,
        0,0,22,176,1,0,0,0,24,191,1,0,0,0,26,195,1,0,0,0,28,199,1,0,0,0,
        30,208,1,0,0,0,32,219,1,0,0,0,34,38,3,2,1,0,35,37,3,6,3,0,36,35,
        1,0,0,0,37,40,1,0,0,0,38,36,1,0,0,0,38,39,1,0,0,0,39,44,1,0,0,0,
        40,38,1,0,0,0,41,43,3,8,4,0,42,41,1,0,0,0,43,46,1,0,0,0,44,42,1,
        0,0,0,44,45,1,0,0,0,45,47,1,0,0,0,46,44,1,0,0,0,47,48,5,0,0,1,48,
        1,1,0,0,0,49,50,5,1,0,0,50,51,3,32,16,0,51,55,5,40,0,0,52,54,3,4,
        2,0,53,52,1,0,0,0,54,57,1,0,0,0,55,53,1,0,0,0,55,56,1,0,0,0,56,3,
        1,0,0,0,57,55,1,0,0,0,58,59,7,0,0,0,59,60,5,51,0,0,60,80,5,40,0,
        0,61,62,5,8,0,0,62,63,5,51,0,0,63,80,5,40,0,0,64,65,5,9,0,0,65,66,
        3,32,16,0,66,67,5,40,0,0,67,80,1,0,0,0,68,69,5,10,0,0,69,74,3,32,
        16,0,70,71,5,42,0,0,71,73,3,32,16,0,72,70,1,0,0,0,73,76,1,0,0,0,
        74,72,1,0,0,0,74,75,1,0,0,0,75,77,1,0,0,0,76,74,1,0,0,0,77,78,5,
        40,0,0,78,80,1,0,0,0,79,58,1,0,0,0,79,61,1,0,0,0,79,64,1,0,0,0,79,
        68,1,0,0,0,80,5,1,0,0,0,81,82,5,11,0,0,82,84,3,32,16,0,83,85,5,51,
        0,0,84,83,1,0,0,0,84,85,1,0,0,0,85,86,1,0,0,0,86,87,5,40,0,0,87,
        109,1,0,0,0,88,89,5,12,0,0,89,90,3,32,16,0,90,91,5,39,0,0,91,94,
        3,30,15,0,92,93,5,14,0,0,93,95,3,30,15,0,94,92,1,0,0,0,94,95,1,0,
        0,0,95,98,1,0,0,0,96,97,5,15,0,0,97,99,3,32,16,0,98,96,1,0,0,0,98,
        99,1,0,0,0,99,100,1,0,0,0,100,101,5,40,0,0,101,109,1,0,0,0,102,103,
        5,13,0,0,103,104,3,32,16,0,104,105,5,39,0,0,105,106,5,51,0,0,106,
        107,5,40,0,0,107,109,1,0,0,0,108,81,1,0,0,0,108,88,1,0,0,0,108,102,
        1,0,0,0,109,7,1,0,0,0,110,115,3,10,5,0,111,115,3,22,11,0,112,115,
        3,24,12,0,113,115,3,26,13,0,114,110,1,0,0,0,114,111,1,0,0,0,114,
        112,1,0,0,0,114,113,1,0,0,0,115,9,1,0,0,0,116,118,7,1,0,0,117,119,
        3,32,16,0,118,117,1,0,0,0,118,119,1,0,0,0,119,121,1,0,0,0,120,122,
        3,12,6,0,121,120,1,0,0,0,121,122,1,0,0,0,122,125,1,0,0,0,123,124,
        5,21,0,0,124,126,3,32,16,0,125,123,1,0,0,0,125,126,1,0,0,0,126,127,
        1,0,0,0,127,131,3,14,7,0,128,130,3,16,8,0,129,128,1,0,0,0,130,133,
        1,0,0,0,131,129,1,0,0,0,131,132,1,0,0,0,132,135,1,0,0,0,133,131,
        1,0,0,0,134,136,3,18,9,0,135,134,1,0,0,0,135,136,1,0,0,0,136,137,
        1,0,0,0,137,138,5,40,0,0,138,11,1,0,0,0,139,140,5,20,0,0,140,145,
        3,32,16,0,141,142,5,42,0,0,142,144,3,32,16,0,143,141,1,0,0,0,144,
        147,1,0,0,0,145,143,1,0,0,0,145,146,1,0,0,0,146,13,1,0,0,0,147,145,
        1,0,0,0,148,149,5,22,0,0,149,151,3,32,16,0,150,148,1,0,0,0,150,151,
        1,0,0,0,151,154,1,0,0,0,152,153,5,23,0,0,153,155,3,32,16,0,154,152,
        1,0,0,0,154,155,1,0,0,0,155,158,1,0,0,0,156,157,5,24,0,0,157,159,
        3,32,16,0,158,156,1,0,0,0,158,159,1,0,0,0,159,15,1,0,0,0,160,161,
        7,2,0,0,161,165,5,49,0,0,162,163,5,25,0,0,163,165,3,30,15,0,164,
        160,1,0,0,0,164,162,1,0,0,0,165,17,1,0,0,0,166,167,5,41,0,0,167,
        168,3,20,10,0,168,169,5,34,0,0,169,170,3,20,10,0,170,19,1,0,0,0,
        171,172,3,32,16,0,172,173,5,43,0,0,173,174,3,32,16,0,174,175,5,44,
        0,0,175,21,1,0,0,0,176,177,5,29,0,0,177,178,5,31,0,0,178,179,5,43,
        0,0,179,180,3,32,16,0,180,181,5,44,0,0,181,182,7,3,0,0,182,183,5,
        49,0,0,183,189,3,28,14,0,184,187,5,30,0,0,185,188,3,28,14,0,186,
        188,3,22,11,0,187,185,1,0,0,0,187,186,1,0,0,0,188,190,1,0,0,0,189,
        184,1,0,0,0,189,190,1,0,0,0,190,23,1,0,0,0,191,192,5,32,0,0,192,
        193,5,49,0,0,193,194,3,28,14,0,194,25,1,0,0,0,195,196,5,33,0,0,196,
        197,5,51,0,0,197,198,5,40,0,0,198,27,1,0,0,0,199,203,5,45,0,0,200,
        202,3,8,4,0,201,200,1,0,0,0,202,205,1,0,0,0,203,201,1,0,0,0,203,
        204,1,0,0,0,204,206,1,0,0,0,205,203,1,0,0,0,206,207,5,46,0,0,207,
        29,1,0,0,0,208,209,5,47,0,0,209,214,5,49,0,0,210,211,5,42,0,0,211,
        213,5,49,0,0,212,210,1,0,0,0,213,216,1,0,0,0,214,212,1,0,0,0,214,
        215,1,0,0,0,215,217,1,0,0,0,216,214,1,0,0,0,217,218,5,48,0,0,218,
        31,1,0,0,0,219,220,7,4,0,0,220,33,1,0,0,0,24,38,44,55,74,79,84,94,
        98,108,114,118,121,125,131,135,145,150,154,158,164,187,189,203,214
    ]

class ManipulationProgramParser ( Parser ):

    grammarFileName = "ManipulationProgram.g4"

    atn = ATNDeserializer().deserialize(serializedATN())

    decisionsToDFA = [ DFA(ds, i) for i, ds in enumerate(atn.decisionToState) ]

    sharedContextCache = PredictionContextCache()

    literalNames = [ "<INVALID>", "'program'", "'assembly'", "'relgraph'", 
                     "'mpset'", "'beliefs'", "'paths'", "'scene'", "'robot'", 
                     "'target'", "'units'", "'tool'", "'pose'", "'path'", 
                     "'quat'", "'in'", "'twist'", "'pull'", "'put'", "'move'", 
                     "'carrying'", "'with'", "'from'", "'to'", "'via'", 
                     "'along'", "'force'", "'torque'", "'rotate'", "'if'", 
                     "'else'", "'belief'", "'retry'", "'abort'", "'->'", 
                     "'>='", "'<='", "'>'", "'<'", "'='", "';'", "':'", 
                     "','", "'('", "')'", "'{'", "'}'", "'['", "']'" ]

    symbolicNames = [ "<INVALID>", "PROGRAM", "ASSEMBLY", "RELGRAPH", "MPSET", 
                      "BELIEFS", "PATHS", "SCENE", "ROBOT", "TARGET", "UNITS", 
                      "TOOL", "POSE", "PATH", "QUAT", "IN", "TWIST", "PULL", 
                      "PUT", "MOVE", "CARRYING", "WITH", "FROM", "TO", "VIA", 
                      "ALONG", "FORCE", "TORQUE", "ROTATE", "IF", "ELSE", 
                      "BELIEF", "RETRY", "ABORT", "ARROW", "GE", "LE", "GT", 
                      "LT", "ASSIGN", "SEMI", "COLON", "COMMA", "LPAREN", 
                      "RPAREN", "LBRACE", "RBRACE", "LBRACK", "RBRACK", 
                      "NUMBER", "ID", "STRING", "LINE_COMMENT", "BLOCK_COMMENT", 
                      "WS", "ERRCHAR" ]

    RULE_program = 0
    RULE_header = 1
    RULE_headerItem = 2
    RULE_declaration = 3
    RULE_statement = 4
    RULE_primitive = 5
    RULE_carrying = 6
    RULE_motion = 7
    RULE_param = 8
    RULE_transition = 9
    RULE_sdofTerm = 10
    RULE_guard = 11
    RULE_retry = 12
    RULE_abort = 13
    RULE_block = 14
    RULE_vector = 15
    RULE_name = 16

    ruleNames =  [ "program", "header", "headerItem", "declaration", "statement", 
                   "primitive", "carrying", "motion", "param", "transition", 
                   "sdofTerm", "guard", "retry", "abort", "block", "vector", 
                   "name" ]

    EOF = Token.EOF
    PROGRAM=1
    ASSEMBLY=2
    RELGRAPH=3
    MPSET=4
    BELIEFS=5
    PATHS=6
    SCENE=7
    ROBOT=8
    TARGET=9
    UNITS=10
    TOOL=11
    POSE=12
    PATH=13
    QUAT=14
    IN=15
    TWIST=16
    PULL=17
    PUT=18
    MOVE=19
    CARRYING=20
    WITH=21
    FROM=22
    TO=23
    VIA=24
    ALONG=25
    FORCE=26
    TORQUE=27
    ROTATE=28
    IF=29
    ELSE=30
    BELIEF=31
    RETRY=32
    ABORT=33
    ARROW=34
    GE=35
    LE=36
    GT=37
    LT=38
    ASSIGN=39
    SEMI=40
    COLON=41
    COMMA=42
    LPAREN=43
    RPAREN=44
    LBRACE=45
    RBRACE=46
    LBRACK=47
    RBRACK=48
    NUMBER=49
    ID=50
    STRING=51
    LINE_COMMENT=52
    BLOCK_COMMENT=53
    WS=54
    ERRCHAR=55

    def __init__(self, input:TokenStream, output:TextIO = sys.stdout):
        super().__init__(input, output)
        self.checkVersion("4.13.2")
        self._interp = ParserATNSimulator(self, self.atn, self.decisionsToDFA, self.sharedContextCache)
        self._predicates = None




    class ProgramContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def header(self):
            return self.getTypedRuleContext(ManipulationProgramParser.HeaderContext,0)


        def EOF(self):
            return self.getToken(ManipulationProgramParser.EOF, 0)

        def declaration(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.DeclarationContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.DeclarationContext,i)


        def statement(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.StatementContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.StatementContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_program

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitProgram" ):
                return visitor.visitProgram(self)
            else:
                return visitor.visitChildren(self)




    def program(self):

        localctx = ManipulationProgramParser.ProgramContext(self, self._ctx, self.state)
        self.enterRule(localctx, 0, self.RULE_program)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 34
            self.header()
            self.state = 38
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 14336) != 0):
                self.state = 35
                self.declaration()
                self.state = 40
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 44
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 13422755840) != 0):
                self.state = 41
                self.statement()
                self.state = 46
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 47
            self.match(ManipulationProgramParser.EOF)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class HeaderContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def PROGRAM(self):
            return self.getToken(ManipulationProgramParser.PROGRAM, 0)

        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)


        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def headerItem(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.HeaderItemContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.HeaderItemContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_header

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitHeader" ):
                return visitor.visitHeader(self)
            else:
                return visitor.visitChildren(self)




    def header(self):

        localctx = ManipulationProgramParser.HeaderContext(self, self._ctx, self.state)
        self.enterRule(localctx, 2, self.RULE_header)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 49
            self.match(ManipulationProgramParser.PROGRAM)
            self.state = 50
            self.name()
            self.state = 51
            self.match(ManipulationProgramParser.SEMI)
            self.state = 55
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 2044) != 0):
                self.state = 52
                self.headerItem()
                self.state = 57
                self._errHandler.sync(self)
                _la = self._input.LA(1)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class HeaderItemContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_headerItem

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class RobotItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def ROBOT(self):
            return self.getToken(ManipulationProgramParser.ROBOT, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitRobotItem" ):
                return visitor.visitRobotItem(self)
            else:
                return visitor.visitChildren(self)


    class TargetItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def TARGET(self):
            return self.getToken(ManipulationProgramParser.TARGET, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitTargetItem" ):
                return visitor.visitTargetItem(self)
            else:
                return visitor.visitChildren(self)


    class FileItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.key = None # Token
            self.copyFrom(ctx)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def ASSEMBLY(self):
            return self.getToken(ManipulationProgramParser.ASSEMBLY, 0)
        def RELGRAPH(self):
            return self.getToken(ManipulationProgramParser.RELGRAPH, 0)
        def MPSET(self):
            return self.getToken(ManipulationProgramParser.MPSET, 0)
        def BELIEFS(self):
            return self.getToken(ManipulationProgramParser.BELIEFS, 0)
        def PATHS(self):
            return self.getToken(ManipulationProgramParser.PATHS, 0)
        def SCENE(self):
            return self.getToken(ManipulationProgramParser.SCENE, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitFileItem" ):
                return visitor.visitFileItem(self)
            else:
                return visitor.visitChildren(self)


    class UnitsItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def UNITS(self):
            return self.getToken(ManipulationProgramParser.UNITS, 0)
        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitUnitsItem" ):
                return visitor.visitUnitsItem(self)
            else:
                return visitor.visitChildren(self)



    def headerItem(self):

        localctx = ManipulationProgramParser.HeaderItemContext(self, self._ctx, self.state)
        self.enterRule(localctx, 4, self.RULE_headerItem)
        self._la = 0 # Token type
        try:
            self.state = 79
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [2, 3, 4, 5, 6, 7]:
                localctx = ManipulationProgramParser.FileItemContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 58
                localctx.key = self._input.LT(1)
                _la = self._input.LA(1)
                if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 252) != 0)):
                    localctx.key = self._errHandler.recoverInline(self)
                else:
                    self._errHandler.reportMatch(self)
                    self.consume()
                self.state = 59
                self.match(ManipulationProgramParser.STRING)
                self.state = 60
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [8]:
                localctx = ManipulationProgramParser.RobotItemContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 61
                self.match(ManipulationProgramParser.ROBOT)
                self.state = 62
                self.match(ManipulationProgramParser.STRING)
                self.state = 63
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [9]:
                localctx = ManipulationProgramParser.TargetItemContext(self, localctx)
                self.enterOuterAlt(localctx, 3)
                self.state = 64
                self.match(ManipulationProgramParser.TARGET)
                self.state = 65
                self.name()
                self.state = 66
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [10]:
                localctx = ManipulationProgramParser.UnitsItemContext(self, localctx)
                self.enterOuterAlt(localctx, 4)
                self.state = 68
                self.match(ManipulationProgramParser.UNITS)
                self.state = 69
                self.name()
                self.state = 74
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                while _la==42:
                    self.state = 70
                    self.match(ManipulationProgramParser.COMMA)
                    self.state = 71
                    self.name()
                    self.state = 76
                    self._errHandler.sync(self)
                    _la = self._input.LA(1)

                self.state = 77
                self.match(ManipulationProgramParser.SEMI)
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class DeclarationContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_declaration

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class PathDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def PATH(self):
            return self.getToken(ManipulationProgramParser.PATH, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def ASSIGN(self):
            return self.getToken(ManipulationProgramParser.ASSIGN, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPathDecl" ):
                return visitor.visitPathDecl(self)
            else:
                return visitor.visitChildren(self)


    class ToolDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def TOOL(self):
            return self.getToken(ManipulationProgramParser.TOOL, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitToolDecl" ):
                return visitor.visitToolDecl(self)
            else:
                return visitor.visitChildren(self)


    class PoseDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def POSE(self):
            return self.getToken(ManipulationProgramParser.POSE, 0)
        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)

        def ASSIGN(self):
            return self.getToken(ManipulationProgramParser.ASSIGN, 0)
        def vector(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.VectorContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.VectorContext,i)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def QUAT(self):
            return self.getToken(ManipulationProgramParser.QUAT, 0)
        def IN(self):
            return self.getToken(ManipulationProgramParser.IN, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPoseDecl" ):
                return visitor.visitPoseDecl(self)
            else:
                return visitor.visitChildren(self)



    def declaration(self):

        localctx = ManipulationProgramParser.DeclarationContext(self, self._ctx, self.state)
        self.enterRule(localctx, 6, self.RULE_declaration)
        self._la = 0 # Token type
        try:
            self.state = 108
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [11]:
                localctx = ManipulationProgramParser.ToolDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 81
                self.match(ManipulationProgramParser.TOOL)
                self.state = 82
                self.name()
                self.state = 84
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==51:
                    self.state = 83
                    self.match(ManipulationProgramParser.STRING)


                self.state = 86
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [12]:
                localctx = ManipulationProgramParser.PoseDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 88
                self.match(ManipulationProgramParser.POSE)
                self.state = 89
                self.name()
                self.state = 90
                self.match(ManipulationProgramParser.ASSIGN)
                self.state = 91
                self.vector()
                self.state = 94
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==14:
                    self.state = 92
                    self.match(ManipulationProgramParser.QUAT)
                    self.state = 93
                    self.vector()


                self.state = 98
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==15:
                    self.state = 96
                    self.match(ManipulationProgramParser.IN)
                    self.state = 97
                    self.name()


                self.state = 100
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [13]:
                localctx = ManipulationProgramParser.PathDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 3)
                self.state = 102
                self.match(ManipulationProgramParser.PATH)
                self.state = 103
                self.name()
                self.state = 104
                self.match(ManipulationProgramParser.ASSIGN)
                self.state = 105
                self.match(ManipulationProgramParser.STRING)
                self.state = 106
                self.match(ManipulationProgramParser.SEMI)
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class StatementContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def primitive(self):
            return self.getTypedRuleContext(ManipulationProgramParser.PrimitiveContext,0)


        def guard(self):
            return self.getTypedRuleContext(ManipulationProgramParser.GuardContext,0)


        def retry(self):
            return self.getTypedRuleContext(ManipulationProgramParser.RetryContext,0)


        def abort(self):
            return self.getTypedRuleContext(ManipulationProgramParser.AbortContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_statement

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitStatement" ):
                return visitor.visitStatement(self)
            else:
                return visitor.visitChildren(self)




    def statement(self):

        localctx = ManipulationProgramParser.StatementContext(self, self._ctx, self.state)
        self.enterRule(localctx, 8, self.RULE_statement)
        try:
            self.state = 114
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [16, 17, 18, 19]:
                self.enterOuterAlt(localctx, 1)
                self.state = 110
                self.primitive()
                pass
            elif token in [29]:
                self.enterOuterAlt(localctx, 2)
                self.state = 111
                self.guard()
                pass
            elif token in [32]:
                self.enterOuterAlt(localctx, 3)
                self.state = 112
                self.retry()
                pass
            elif token in [33]:
                self.enterOuterAlt(localctx, 4)
                self.state = 113
                self.abort()
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class PrimitiveContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser
            self.op = None # Token

        def motion(self):
            return self.getTypedRuleContext(ManipulationProgramParser.MotionContext,0)


        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def TWIST(self):
            return self.getToken(ManipulationProgramParser.TWIST, 0)

        def PULL(self):
            return self.getToken(ManipulationProgramParser.PULL, 0)

        def PUT(self):
            return self.getToken(ManipulationProgramParser.PUT, 0)

        def MOVE(self):
            return self.getToken(ManipulationProgramParser.MOVE, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def carrying(self):
            return self.getTypedRuleContext(ManipulationProgramParser.CarryingContext,0)


        def WITH(self):
            return self.getToken(ManipulationProgramParser.WITH, 0)

        def param(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.ParamContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.ParamContext,i)


        def transition(self):
            return self.getTypedRuleContext(ManipulationProgramParser.TransitionContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_primitive

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPrimitive" ):
                return visitor.visitPrimitive(self)
            else:
                return visitor.visitChildren(self)




    def primitive(self):

        localctx = ManipulationProgramParser.PrimitiveContext(self, self._ctx, self.state)
        self.enterRule(localctx, 10, self.RULE_primitive)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 116
            localctx.op = self._input.LT(1)
            _la = self._input.LA(1)
            if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 983040) != 0)):
                localctx.op = self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
            self.state = 118
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==50 or _la==51:
                self.state = 117
                self.name()


            self.state = 121
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==20:
                self.state = 120
                self.carrying()


            self.state = 125
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==21:
                self.state = 123
                self.match(ManipulationProgramParser.WITH)
                self.state = 124
                self.name()


            self.state = 127
            self.motion()
            self.state = 131
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 503316480) != 0):
                self.state = 128
                self.param()
                self.state = 133
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 135
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==41:
                self.state = 134
                self.transition()


            self.state = 137
            self.match(ManipulationProgramParser.SEMI)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class CarryingContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def CARRYING(self):
            return self.getToken(ManipulationProgramParser.CARRYING, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_carrying

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitCarrying" ):
                return visitor.visitCarrying(self)
            else:
                return visitor.visitChildren(self)




    def carrying(self):

        localctx = ManipulationProgramParser.CarryingContext(self, self._ctx, self.state)
        self.enterRule(localctx, 12, self.RULE_carrying)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 139
            self.match(ManipulationProgramParser.CARRYING)
            self.state = 140
            self.name()
            self.state = 145
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while _la==42:
                self.state = 141
                self.match(ManipulationProgramParser.COMMA)
                self.state = 142
                self.name()
                self.state = 147
                self._errHandler.sync(self)
                _la = self._input.LA(1)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class MotionContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def FROM(self):
            return self.getToken(ManipulationProgramParser.FROM, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def TO(self):
            return self.getToken(ManipulationProgramParser.TO, 0)

        def VIA(self):
            return self.getToken(ManipulationProgramParser.VIA, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_motion

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitMotion" ):
                return visitor.visitMotion(self)
            else:
                return visitor.visitChildren(self)




    def motion(self):

        localctx = ManipulationProgramParser.MotionContext(self, self._ctx, self.state)
        self.enterRule(localctx, 14, self.RULE_motion)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 150
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==22:
                self.state = 148
                self.match(ManipulationProgramParser.FROM)
                self.state = 149
                self.name()


            self.state = 154
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==23:
                self.state = 152
                self.match(ManipulationProgramParser.TO)
                self.state = 153
                self.name()


            self.state = 158
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==24:
                self.state = 156
                self.match(ManipulationProgramParser.VIA)
                self.state = 157
                self.name()


        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class ParamContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_param

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class AlongParamContext(ParamContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.ParamContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def ALONG(self):
            return self.getToken(ManipulationProgramParser.ALONG, 0)
        def vector(self):
            return self.getTypedRuleContext(ManipulationProgramParser.VectorContext,0)


        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitAlongParam" ):
                return visitor.visitAlongParam(self)
            else:
                return visitor.visitChildren(self)


    class ScalarParamContext(ParamContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.ParamContext
            super().__init__(parser)
            self.kind = None # Token
            self.copyFrom(ctx)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)
        def FORCE(self):
            return self.getToken(ManipulationProgramParser.FORCE, 0)
        def TORQUE(self):
            return self.getToken(ManipulationProgramParser.TORQUE, 0)
        def ROTATE(self):
            return self.getToken(ManipulationProgramParser.ROTATE, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitScalarParam" ):
                return visitor.visitScalarParam(self)
            else:
                return visitor.visitChildren(self)



    def param(self):

        localctx = ManipulationProgramParser.ParamContext(self, self._ctx, self.state)
        self.enterRule(localctx, 16, self.RULE_param)
        self._la = 0 # Token type
        try:
            self.state = 164
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [26, 27, 28]:
                localctx = ManipulationProgramParser.ScalarParamContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 160
                localctx.kind = self._input.LT(1)
                _la = self._input.LA(1)
                if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 469762048) != 0)):
                    localctx.kind = self._errHandler.recoverInline(self)
                else:
                    self._errHandler.reportMatch(self)
                    self.consume()
                self.state = 161
                self.match(ManipulationProgramParser.NUMBER)
                pass
            elif token in [25]:
                localctx = ManipulationProgramParser.AlongParamContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 162
                self.match(ManipulationProgramParser.ALONG)
                self.state = 163
                self.vector()
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class TransitionContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def COLON(self):
            return self.getToken(ManipulationProgramParser.COLON, 0)

        def sdofTerm(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.SdofTermContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.SdofTermContext,i)


        def ARROW(self):
            return self.getToken(ManipulationProgramParser.ARROW, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_transition

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitTransition" ):
                return visitor.visitTransition(self)
            else:
                return visitor.visitChildren(self)




    def transition(self):

        localctx = ManipulationProgramParser.TransitionContext(self, self._ctx, self.state)
        self.enterRule(localctx, 18, self.RULE_transition)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 166
            self.match(ManipulationProgramParser.COLON)
            self.state = 167
            self.sdofTerm()
            self.state = 168
            self.match(ManipulationProgramParser.ARROW)
            self.state = 169
            self.sdofTerm()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class SdofTermContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def LPAREN(self):
            return self.getToken(ManipulationProgramParser.LPAREN, 0)

        def RPAREN(self):
            return self.getToken(ManipulationProgramParser.RPAREN, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_sdofTerm

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitSdofTerm" ):
                return visitor.visitSdofTerm(self)
            else:
                return visitor.visitChildren(self)




    def sdofTerm(self):

        localctx = ManipulationProgramParser.SdofTermContext(self, self._ctx, self.state)
        self.enterRule(localctx, 20, self.RULE_sdofTerm)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 171
            self.name()
            self.state = 172
            self.match(ManipulationProgramParser.LPAREN)
            self.state = 173
            self.name()
            self.state = 174
            self.match(ManipulationProgramParser.RPAREN)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class GuardContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser
            self.cmp = None # Token

        def IF(self):
            return self.getToken(ManipulationProgramParser.IF, 0)

        def BELIEF(self):
            return self.getToken(ManipulationProgramParser.BELIEF, 0)

        def LPAREN(self):
            return self.getToken(ManipulationProgramParser.LPAREN, 0)

        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)


        def RPAREN(self):
            return self.getToken(ManipulationProgramParser.RPAREN, 0)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)

        def block(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.BlockContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.BlockContext,i)


        def GE(self):
            return self.getToken(ManipulationProgramParser.GE, 0)

        def GT(self):
            return self.getToken(ManipulationProgramParser.GT, 0)

        def LE(self):
            return self.getToken(ManipulationProgramParser.LE, 0)

        def LT(self):
            return self.getToken(ManipulationProgramParser.LT, 0)

        def ELSE(self):
            return self.getToken(ManipulationProgramParser.ELSE, 0)

        def guard(self):
            return self.getTypedRuleContext(ManipulationProgramParser.GuardContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_guard

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitGuard" ):
                return visitor.visitGuard(self)
            else:
                return visitor.visitChildren(self)




    def guard(self):

        localctx = ManipulationProgramParser.GuardContext(self, self._ctx, self.state)
        self.enterRule(localctx, 22, self.RULE_guard)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 176
            self.match(ManipulationProgramParser.IF)
            self.state = 177
            self.match(ManipulationProgramParser.BELIEF)
            self.state = 178
            self.match(ManipulationProgramParser.LPAREN)
            self.state = 179
            self.name()
            self.state = 180
            self.match(ManipulationProgramParser.RPAREN)
            self.state = 181
            localctx.cmp = self._input.LT(1)
            _la = self._input.LA(1)
            if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 515396075520) != 0)):
                localctx.cmp = self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
            self.state = 182
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 183
            self.block()
            self.state = 189
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==30:
                self.state = 184
                self.match(ManipulationProgramParser.ELSE)
                self.state = 187
                self._errHandler.sync(self)
                token = self._input.LA(1)
                if token in [45]:
                    self.state = 185
                    self.block()
                    pass
                elif token in [29]:
                    self.state = 186
                    self.guard()
                    pass
                else:
                    raise NoViableAltException(self)



        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class RetryContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def RETRY(self):
            return self.getToken(ManipulationProgramParser.RETRY, 0)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)

        def block(self):
            return self.getTypedRuleContext(ManipulationProgramParser.BlockContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_retry

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitRetry" ):
                return visitor.visitRetry(self)
            else:
                return visitor.visitChildren(self)




    def retry(self):

        localctx = ManipulationProgramParser.RetryContext(self, self._ctx, self.state)
        self.enterRule(localctx, 24, self.RULE_retry)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 191
            self.match(ManipulationProgramParser.RETRY)
            self.state = 192
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 193
            self.block()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class AbortContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def ABORT(self):
            return self.getToken(ManipulationProgramParser.ABORT, 0)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_abort

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitAbort" ):
                return visitor.visitAbort(self)
            else:
                return visitor.visitChildren(self)




    def abort(self):

        localctx = ManipulationProgramParser.AbortContext(self, self._ctx, self.state)
        self.enterRule(localctx, 26, self.RULE_abort)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 195
            self.match(ManipulationProgramParser.ABORT)
            self.state = 196
            self.match(ManipulationProgramParser.STRING)
            self.state = 197
            self.match(ManipulationProgramParser.SEMI)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class BlockContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def LBRACE(self):
            return self.getToken(ManipulationProgramParser.LBRACE, 0)

        def RBRACE(self):
            return self.getToken(ManipulationProgramParser.RBRACE, 0)

        def statement(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.StatementContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.StatementContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_block

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitBlock" ):
                return visitor.visitBlock(self)
            else:
                return visitor.visitChildren(self)




    def block(self):

        localctx = ManipulationProgramParser.BlockContext(self, self._ctx, self.state)
        self.enterRule(localctx, 28, self.RULE_block)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 199
            self.match(ManipulationProgramParser.LBRACE)
            self.state = 203
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 13422755840) != 0):
                self.state = 200
                self.statement()
                self.state = 205
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 206
            self.match(ManipulationProgramParser.RBRACE)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class VectorContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def LBRACK(self):
            return self.getToken(ManipulationProgramParser.LBRACK, 0)

        def NUMBER(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.NUMBER)
            else:
                return self.getToken(ManipulationProgramParser.NUMBER, i)

        def RBRACK(self):
            return self.getToken(ManipulationProgramParser.RBRACK, 0)

        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_vector

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitVector" ):
                return visitor.visitVector(self)
            else:
                return visitor.visitChildren(self)




    def vector(self):

        localctx = ManipulationProgramParser.VectorContext(self, self._ctx, self.state)
        self.enterRule(localctx, 30, self.RULE_vector)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 208
            self.match(ManipulationProgramParser.LBRACK)
            self.state = 209
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 214
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while _la==42:
                self.state = 210
                self.match(ManipulationProgramParser.COMMA)
                self.state = 211
                self.match(ManipulationProgramParser.NUMBER)
                self.state = 216
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 217
            self.match(ManipulationProgramParser.RBRACK)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class NameContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def ID(self):
            return self.getToken(ManipulationProgramParser.ID, 0)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_name

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitName" ):
                return visitor.visitName(self)
            else:
                return visitor.visitChildren(self)




    def name(self):

        localctx = ManipulationProgramParser.NameContext(self, self._ctx, self.state)
        self.enterRule(localctx, 32, self.RULE_name)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 219
            _la = self._input.LA(1)
            if not(_la==50 or _la==51):
                self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx





